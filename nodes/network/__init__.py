"""Curve network formation: Shape stroke preprocessing, clustering, consolidation, topology."""
