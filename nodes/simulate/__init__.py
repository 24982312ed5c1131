"""The MR.Sketch-like sketch simulator: archetypes (ground truth) and drawing behaviour."""
