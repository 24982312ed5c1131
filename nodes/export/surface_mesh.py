"""The surface mesh as PLY (a patch id per triangle) or OBJ (a group per patch), as bytes."""
from __future__ import annotations

import numpy as np

from nodes.surface.patches import Patches

from ._common import checked_patches

FORMATS = ("ply", "obj")

# Why the bytes are written here and not by open3d (checked with open3d 0.20): the legacy
# ``TriangleMesh`` has no per-triangle attributes, and the tensor ``t.io.write_triangle_mesh``
# drops custom triangle attributes (a ``patch`` attribute is not in the PLY it writes); its OBJ
# writers make no groups (legacy) or a single ``g Object1`` with a ``mtllib`` that points to a
# file nobody writes (tensor/assimp); and the ASCII writers round coordinates to 6 significant
# digits. Both formats are simple, so they are written directly, exactly and deterministically;
# the tests read them back with open3d.


def surface_mesh(patches: Patches, *, format: str = "ply") -> bytes:
    """The patches' welded triangle mesh as the bytes of a PLY or OBJ file.

    Parameters
    ----------
    patches : Patches
        V vertices (metres), T triangles, each with its patch id 0..P−1.
    format : {"ply", "obj"}
        ``"ply"``: binary little-endian PLY; ``element vertex V`` with ``double x, y, z``
        (metres) and ``element face T`` with ``list uchar int vertex_indices`` and
        ``int patch`` (the triangle's patch id, as in ``patches.json``), triangles in the
        order of ``patches.triangles``. ``"obj"``: text OBJ, the V vertices (exact decimal
        round-trip of the doubles) then one ``g patch_<id>`` group per patch (every patch,
        ascending) holding its triangles (``f`` lines, 1-based) in their order.

    Returns
    -------
    bytes
        The file. Vertex numbering is that of ``patches.vertices`` in both formats (vertices
        no triangle uses, such as samples of curves bounding no face, are kept). Same input,
        same bytes.

    Raises
    ------
    ValueError
        An unknown *format*, or non-finite vertices.
    """
    if format not in FORMATS:
        raise ValueError(f"expected format in {FORMATS}, got {format!r}")
    checked_patches(patches)
    vertices = np.asarray(patches.vertices, np.float64)
    triangles = np.asarray(patches.triangles, np.int64)
    patch = np.asarray(patches.triangle_patch, np.int64)
    if format == "ply":
        return _ply(vertices, triangles, patch)
    return _obj(vertices, triangles, patch, patches.n_patches)


def _ply(vertices: np.ndarray, triangles: np.ndarray, patch: np.ndarray) -> bytes:
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        "comment s2s surface: one patch id per triangle (patches.json)\n"
        f"element vertex {len(vertices)}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {len(triangles)}\nproperty list uchar int vertex_indices\nproperty int patch\n"
        "end_header\n"
    )
    face = np.zeros(len(triangles), dtype=np.dtype([("n", "u1"), ("v", "<i4", (3,)), ("patch", "<i4")]))
    face["n"], face["v"], face["patch"] = 3, triangles, patch
    return header.encode("ascii") + vertices.astype("<f8").tobytes() + face.tobytes()


def _obj(vertices: np.ndarray, triangles: np.ndarray, patch: np.ndarray, n_patches: int) -> bytes:
    lines = [f"# s2s surface: {len(vertices)} vertices, {len(triangles)} triangles, {n_patches} patches (patches.json)"]
    lines += [f"v {x!r} {y!r} {z!r}" for x, y, z in vertices.tolist()]
    faces = (triangles + 1).tolist()
    for p in range(n_patches):
        lines.append(f"g patch_{p}")
        lines += [f"f {a} {b} {c}" for a, b, c in (faces[t] for t in np.flatnonzero(patch == p))]
    return ("\n".join(lines) + "\n").encode("ascii")
