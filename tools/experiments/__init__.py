"""The studies behind results/: each one's manifest in configs/experiments/,
run and reported by tools/run_experiment.py (one module per study)."""
