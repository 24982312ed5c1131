"""Renderings and reports (pure: they return bytes, the CLI writes them)."""
