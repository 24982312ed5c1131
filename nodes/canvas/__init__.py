"""MR.Sketch canvases: unit primitives placed by a 4x4 transform.

Local conventions (unit primitive, before the transform):

========  ==========================================================
plane     square ``[-0.5, 0.5]^2`` at ``z = 0``, normal ``+z``
cube      box ``[-0.5, 0.5]^3``, outward normals
sphere    radius 0.5 about the origin
cylinder  radius 0.5 about the ``z`` axis, ``z`` in ``[-0.5, 0.5]``, with caps
========  ==========================================================

The canvas centre (``CP`` in the paper's Scribble coefficient) is ``transform @ (0, 0, 0, 1)``.
Spheres and cylinders are scaled uniformly in local x and y.
"""
