"""Per-stroke features of the stroke type classifier (the paper's section "Feature Extraction").

:func:`~nodes.features.stroke_features.stroke_features` computes the 11 features of the
paper's Table "Extracted features" for every stroke of one sketch and returns them as a
:class:`~nodes.features.feature_table.FeatureTable`, with the GEO / STY columns of the
Table "Relevance table for extracted features" alongside.
"""
