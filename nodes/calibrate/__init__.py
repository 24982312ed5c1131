"""Calibration: the curves a sketch's strokes were meant to draw, per-stroke statistics that mean the
same on simulated and real strokes, and their comparison."""
