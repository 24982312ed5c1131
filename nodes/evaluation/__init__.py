"""Every stage's ground-truth scores, per sketch and grouped, beside the baselines (the evaluation report's tables)."""
