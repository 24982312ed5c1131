"""The 4D sketch: its artifact types, the interchange format and the importers."""
