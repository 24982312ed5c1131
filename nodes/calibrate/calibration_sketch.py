"""The sketch of one calibration item: a stored simulated sketch, or a real sketch file imported."""
from __future__ import annotations

from nodes.sketch.import_sketch import import_sketch
from nodes.sketch.model import Sketch


def calibration_sketch(stored: Sketch | None, data: bytes | None, name: str) -> Sketch:
    """*stored* when given (a dataset sketch read from the store), else *data* imported.

    Parameters
    ----------
    stored : Sketch or None
        A simulated sketch artifact.
    data : bytes or None
        A sketch file's content (any format :func:`~nodes.sketch.import_sketch.import_sketch` reads).
    name : str
        The file's name (format by suffix, error messages, the sketch id).

    Returns
    -------
    Sketch

    Raises
    ------
    ValueError
        Both or neither of *stored* and *data*.
    InputError
        The importer's error.
    """
    if (stored is None) == (data is None):
        raise ValueError(f"{name}: expected exactly one of a stored sketch and file bytes, got "
                         f"{'both' if stored is not None else 'neither'}")
    return stored if stored is not None else import_sketch(data, name)
