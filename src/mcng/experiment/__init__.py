"""The experiments: behaviour trials and metrics, seed-aware statistics, claims and verdicts,
sweeps."""
