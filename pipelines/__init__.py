"""Pipeline assembly (wiring only) and the registry of runnable jobs."""
