"""What the workflow runs: configuration, each stage's slice of it, intermediate files, logs,
provenance."""
