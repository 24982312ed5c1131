"""Stroke type recognition: significance of the features, the ablation study, the classifier."""
