"""Utilities every layer uses: atomic output files, progress, seeds, YAML."""
