"""Surfacing the curve network: Scribble clustering, cycle discovery, triangulated patches."""
