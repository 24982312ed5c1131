"""The CASSIE sample (real sketches drawn in another system): all strokes as Shape, scored against its sketch graph."""
