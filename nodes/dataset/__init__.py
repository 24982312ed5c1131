"""Dataset-level statistics of sketches (the paper's Table "Dataset statistics")."""
