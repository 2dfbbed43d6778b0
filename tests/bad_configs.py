"""Kinds of bad configuration, each with the key its error message must name.

Shared by the unit tests of mcng.config and the workflow tests that run Snakemake on them.
"""

BAD_EDITS = [
    ("wrong type", lambda c: c["collect"].update(transitions="many"), "collect.transitions"),
    ("out of range", lambda c: c["camera"].update(noise_std=-1), "camera.noise_std"),
    ("unknown key", lambda c: c["nets"]["mcng2"].update(stepz=5), "nets.mcng2.stepz"),
    ("unknown top key", lambda c: c.update(seed=[0]), "seed: unknown key"),
    ("missing key", lambda c: c["robot"].pop("turn_deg"), "robot: 'turn_deg' is a required"),
    ("empty seed list", lambda c: c.update(seeds=[]), "seeds"),
    ("duplicate seeds", lambda c: c.update(seeds=[1, 1]), "seeds"),
    ("negative seed", lambda c: c.update(seeds=[-3]), "seeds[0]"),
    ("missing scenario", lambda c: c.update(scenario="data/scenarios/nope.yaml"), "scenario"),
    ("bad policy", lambda c: c["sensorimotor"].update(policy="greedy"), "sensorimotor.policy"),
    ("m at or below -1", lambda c: c["nets"]["ng"].update(m=-1), "nets.ng.m"),
    ("epsilon above 1", lambda c: c["gas"].update(eps_initial=1.5), "gas.eps_initial"),
    ("seven receptive fields", lambda c: c["camera"]["receptive_fields"].pop(),
     "camera.receptive_fields"),
    ("bad net name", lambda c: c["nets"].update({"Bad Net": c["nets"]["ng"]}), "nets"),
]
BAD_IDS = [kind for kind, _, _ in BAD_EDITS]
