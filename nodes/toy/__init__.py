"""A toy signal-processing pipeline's stages, used to exercise and benchmark the engine."""
