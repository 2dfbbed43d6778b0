"""The learning curve's per-seed rows: the contract between the stage that tries every net at
each checkpoint of its life (:mod:`mcng.experiment.curve_trials`) and the analysis that reads
them (:mod:`mcng.experiment.learning_curves`).  Light on purpose: both import it, and neither's
edits should rerun the other's stage."""

from __future__ import annotations

# One row per seed, net, checkpoint (steps lived) and side: its trials and collisions, the
# winner entropy of its map on the seed's random walk (empty for a map that is no gas), and the
# collisions it lived through getting there.
PER_SEED_COLUMNS = ("seed", "net", "learning", "steps", "side", "trials", "collisions",
                    "entropy", "lived_collisions")
# How a net learned its map: on the closed set of its walk, or while it acted.
CLOSED_SET, WHILE_ACTING = "closed set", "while acting"
# The curve's starts: the named starts' nominal and jittered trials (the safe trials measure
# something else).
SIDES = ("left", "right")
