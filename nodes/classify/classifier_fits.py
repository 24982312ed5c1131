"""The models the stroke type classifier is made of, one element each, for the engine to fan out."""
from __future__ import annotations

from typing import Any

from s2s_graph.constraints import Annotated, Interval, Options, check_parameters

from .feature_subsets import SUBSETS


def classifier_fits(*, subset: Annotated[str, Options(SUBSETS)] = "GEO|STY",
                    fallback_subset: Annotated[str, Options(SUBSETS)] = "GEO",
                    n_folds: Annotated[int, Interval(2)] = 5) -> dict[str, dict[str, Any]]:
    """Per feature subset, one model per sketch fold and one final model.

    Each element is fitted on its own (:func:`~nodes.classify.fit_stroke_model.fit_stroke_model`)
    and the fits are gathered into one classifier
    (:func:`~nodes.classify.assemble_classifier.assemble_classifier`).

    Parameters
    ----------
    subset, fallback_subset : str
        Feature subsets of :data:`~nodes.classify.feature_subsets.SUBSETS` for the main model
        (paper: GEO∨STY) and for sketches lacking stylus or time data (GEO: the features
        computed from geometry alone).
    n_folds : int
        Sketch folds of the cross-fitting.

    Returns
    -------
    dict
        ``{"GEO|STY fold 0": {"role": "main", "subset": "GEO|STY", "fold": 0, "n_folds": 5}, …,
        "GEO|STY final": {…, "fold": None}, "GEO fold 0": {"role": "fallback", …}, …}``.

    Examples
    --------
    >>> list(classifier_fits(n_folds=2))
    ['GEO|STY fold 0', 'GEO|STY fold 1', 'GEO|STY final', 'GEO fold 0', 'GEO fold 1', 'GEO final']
    """
    check_parameters(classifier_fits, locals())
    return {
        f"{name} {'final' if k is None else f'fold {k}'}": {"role": role, "subset": name, "fold": k, "n_folds": n_folds}
        for role, name in (("main", subset), ("fallback", fallback_subset))
        for k in [*range(n_folds), None]
    }
