"""Model-side learners the paper compares EP with: PG, AC (stable-baselines3) and GPS,
all on the same model and reward as EP (``dedp-sumo benchmark``)."""
