"""Every exception the engine raises, in one place.

All derive from :class:`S2SError`, so a caller can catch engine failures without
catching programming errors. Messages follow "expected … got …" where a value is wrong.
"""
from __future__ import annotations

import difflib
from collections.abc import Iterable


class S2SError(Exception):
    """Base class of every engine error."""


class PipelineError(S2SError):
    """A pipeline is malformed: unknown name, duplicate output, cycle, bad scope."""


class ParameterError(S2SError):
    """A parameter override names an unknown node/parameter or has a value of the wrong type."""


class RunFailedError(S2SError):
    """A run finished with failed executions (the message names the first)."""


class StoreError(S2SError):
    """The artifact store cannot be opened, read or written."""


class CorruptArtifactError(StoreError):
    """An artifact is incomplete (no commit marker) or its bytes do not match its manifest."""


class ArtifactTypeError(S2SError):
    """A node returned a value its declared output type cannot store."""


class InputError(S2SError):
    """Bad user input (a sketch file, a field of a stroke).

    The message names the file, the sketch, the stroke and the field where they are known.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        sketch: str | None = None,
        stroke: int | str | None = None,
        field: str | None = None,
    ) -> None:
        self.file, self.sketch, self.stroke, self.field = file, sketch, stroke, field
        where = [
            f"{label} {_printable(value)}"
            for label, value in (("file", file), ("sketch", sketch), ("stroke", stroke), ("field", field))
            if value is not None
        ]
        super().__init__(f"{', '.join(where)}: {message}" if where else message)


def _printable(value: object) -> str:
    """*value* as text, quoted (``repr``) when it holds a line break or another control character,
    so a key read from a file cannot split the one-line message."""
    text = str(value)
    return repr(text) if any(not c.isprintable() for c in text) else text


def close_matches(name: str, candidates: Iterable[str]) -> str:
    """Return a " (did you mean …?)" hint for *name*, or an empty string."""
    matches = difflib.get_close_matches(name, list(candidates), n=3, cutoff=0.5)
    return f" (did you mean {', '.join(repr(m) for m in matches)}?)" if matches else ""
