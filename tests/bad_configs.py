"""Kinds of bad configuration, each with the key its error message must name.

Shared by the unit tests of mcng.pipeline.config and the workflow tests that run Snakemake on them.
"""

BAD_EDITS = [
    ("wrong type", lambda c: c["collect"].update(transitions="many"), "collect.transitions"),
    ("out of range", lambda c: c["camera"].update(noise_std=-1), "camera.noise_std"),
    ("odd image size", lambda c: c["camera"].update(image_size=95), "camera.image_size"),
    ("unknown key", lambda c: c["nets"]["mcng2"].update(stepz=5), "nets.mcng2.stepz"),
    ("unknown top key", lambda c: c.update(seed=[0]), "seed: unknown key"),
    ("missing key", lambda c: c["robot"].pop("turn_deg"), "robot: 'turn_deg' is a required"),
    ("empty seed list", lambda c: c.update(seeds=[]), "seeds"),
    ("duplicate seeds", lambda c: c.update(seeds=[1, 1]), "seeds"),
    ("negative seed", lambda c: c.update(seeds=[-3]), "seeds[0]"),
    ("missing scenario", lambda c: c.update(scenario="data/scenarios/nope.yaml"), "scenario"),
    ("bad policy", lambda c: c["sensorimotor"].update(policy="greedy"), "sensorimotor.policy"),
    ("m at or below -1", lambda c: c["nets"]["mcng1"].update(m=-1), "nets.mcng1.m"),
    ("unknown control rule", lambda c: c["nets"]["mcng1"].update(control="maybe"),
     "nets.mcng1.control"),
    ("eps0 zero", lambda c: c["gas"].update(eps0=0), "gas.eps0"),
    ("eps0 negative on a net", lambda c: c["nets"]["mcng2"].update(eps0=-0.5),
     "nets.mcng2.eps0"),
    ("m on a net without control", lambda c: c["nets"]["ng"].update(m=0.5), "nets.ng.m"),
    ("eps0 on a smoothed net", lambda c: c["nets"]["mcng1_smoothed"].update(eps0=0.5),
     "nets.mcng1_smoothed.eps0"),
    ("epsilon above 1", lambda c: c["gas"].update(eps_initial=1.5), "gas.eps_initial"),
    ("seven receptive fields", lambda c: c["camera"]["receptive_fields"].pop(),
     "camera.receptive_fields"),
    ("no near threshold", lambda c: c["situations"].update(near=0), "situations.near"),
    ("controlled net alone", lambda c: c["nets"].update(
        mcng3={"n_units": 40, "steps": 10, "control": "smoothed"}), "nets.mcng3"),
    ("bad net name", lambda c: c["nets"].update({"Bad Net": c["nets"]["ng"]}), "nets"),
    # Values the schema alone accepts but a stage would refuse after minutes of work.
    ("integer-valued float n_units", lambda c: c["nets"]["ng"].update(n_units=30.0),
     "nets.ng.n_units: 30.0 is not of type 'integer'"),
    ("integer-valued float max_points", lambda c: c["dimension"].update(max_points=2000.0),
     "dimension.max_points: 2000.0 is not of type 'integer'"),
    ("integer-valued float max_steps", lambda c: c["trials"].update(max_steps=80.0),
     "trials.max_steps: 80.0 is not of type 'integer'"),
    ("negative safe margin", lambda c: c["trials"].update(safe_margin=-1), "trials.safe_margin"),
    ("zero onset turns", lambda c: c["behaviour"].update(onset_turns=0),
     "behaviour.onset_turns"),
    ("huge Theiler window", lambda c: c["dimension"].update(theiler_window=10**12),
     "dimension.theiler_window: 1000000000000 must be less than half"),
    ("scenario without a left start",
     lambda c: c.update(scenario="tests/data/scenario_without_left_start.yaml"),
     "starts: missing 'left'"),
    ("scenario with an enclosed start",
     lambda c: c.update(scenario="tests/data/scenario_with_an_enclosed_start.yaml"),
     "starts['left']: the robot (radius 0.0275 m) at (0.1, 0.4) cannot reach its goal line"),
    ("too few units for the magnification fit",
     lambda c: c["magnification"]["cases"][0].update(n_units=5),
     "magnification.cases[0].n_units: 5 is too few"),
    ("empty elevation range", lambda c: c["camera"].update(elevation_min_deg=0.0,
                                                           elevation_max_deg=0.0),
     "camera.elevation_min_deg: must be below camera.elevation_max_deg"),
    ("more units than transitions",
     lambda c: (c["collect"].update(transitions=100), c["nets"]["ng"].update(n_units=200)),
     "nets.ng.n_units: 200 is more than collect.transitions (100)"),
    ("NaN turn", lambda c: c["robot"].update(turn_deg=float("nan")),
     "robot.turn_deg: must be a finite number, got nan"),
    ("infinite reward", lambda c: c["reward"].update(straight=float("inf")),
     "reward.straight: must be a finite number, got inf"),
    ("sweep of an unknown net", lambda c: c["sweep"].update(n_units=[10], nets=["mcng9"]),
     "sweep.nets[0]: 'mcng9' is not a configured net"),
    ("sweep of no net", lambda c: c["sweep"].update(nets=[]), "sweep.nets"),
    ("sweep of a controlled net alone",
     lambda c: c["sweep"].update(n_units=[10], nets=["mcng2"]),
     "sweep.nets: mcng2 is sized to 10 neurons but no plain net is"),
    ("unsorted histogram edges",
     lambda c: c["situations"].update(histogram_edges=[0.0, 0.05, 0.02, 0.10]),
     "situations.histogram_edges: must increase strictly, got [0.0, 0.05, 0.02, 0.1]"),
    ("near beyond far", lambda c: c["situations"].update(near=0.2, far=0.1),
     "situations.near: 0.2 must be below situations.far (0.1)"),
    ("net named as a sweep copy",
     lambda c: (c["nets"].update(ng_n10={**c["nets"]["ng"], "n_units": 20}),
                c["sweep"].update(n_units=[10], nets=["ng"])),
     "nets.ng_n10: the neuron sweep names its copy of ng at sweep.n_units[0] = 10 so too"),
    ("sensitivity grid of one axis",
     lambda c: c.update(sensitivity={"grid": {"depth": {"sensorimotor.depth": [1, 2]}}}),
     "sensitivity.grid"),
    ("sensitivity grid of words",
     lambda c: c.update(sensitivity={"grid": {"depth": {"sensorimotor.depth": ["one"]},
                                              "collision": {"reward.collision": [-1.0]}}}),
     "sensitivity.grid.depth.sensorimotor.depth[0]"),
    # The constants map (config/constants.yaml): gas keys of the literal rule only; no cap
    # is null, not a word.
    ("constants map of a planner key",
     lambda c: c.update(sensitivity={"constants": {"depth": {"sensorimotor.depth": [1]}}}),
     "sensitivity.constants.depth: 'sensorimotor.depth' is not one of"),
    ("no cap spelled as a word",
     lambda c: c.update(sensitivity={"constants": {"cap": {"gas.eps_max": [0.5, "none"]}}}),
     "sensitivity.constants.cap.gas.eps_max[1]"),
    ("cap above 1", lambda c: c["gas"].update(eps_max=1.5), "gas.eps_max"),
    ("robot too large for its starts", lambda c: c["robot"].update(body_diameter=0.3),
     "robot.body_diameter: the robot does not fit at"),
    # The perfect-map control (map: perfect).
    ("unknown map kind", lambda c: c["nets"]["perfect"].update(map="oracle"),
     "nets.perfect.map: 'oracle' is not one of ['gas', 'perfect']"),
    ("gas setting on a perfect map", lambda c: c["nets"]["perfect"].update(n_units=30),
     "nets.perfect.n_units: unknown key"),
    ("perfect map without its bins", lambda c: c["nets"]["perfect"].pop("edges_steps"),
     "nets.perfect: 'edges_steps' is a required property"),
    ("unsorted perfect-map edges", lambda c: c["nets"]["perfect"].update(edges_steps=[5, 1]),
     "nets.perfect.edges_steps: must increase strictly, got [5, 1]"),
    ("too many perfect-map situations",
     lambda c: c["nets"]["perfect"].update(turns=[-6, -4, -1, 0, 1, 4, 6]),
     "nets.perfect.turns: 7 directions of 3 bins make 2187 situations, more than 1000"),
    ("sweep of a perfect map", lambda c: c["sweep"].update(n_units=[10], nets=["perfect"]),
     "sweep.nets[0]: 'perfect' is a perfect map, which has no units to sweep"),
    ("perfect map alone", lambda c: c.update(nets={"perfect": c["nets"]["perfect"]}),
     "nets: no gas among them"),
    # The utility net (control: utility, config/beyond.yaml).
    ("utility net without its gain", lambda c: c["nets"].update(
        utility={"n_units": 30, "steps": 10, "control": "utility", "utility_discount": 0.9}),
     "nets.utility: a net with control: utility needs utility_gain"),
    ("utility setting on a plain net", lambda c: c["nets"]["ng"].update(utility_gain=1.0),
     "nets.ng.utility_gain: only utility nets use it"),
    ("utility discount above 1", lambda c: c["nets"].update(
        utility={"n_units": 30, "steps": 10, "control": "utility", "utility_gain": 1.0,
                 "utility_discount": 1.5}), "nets.utility.utility_discount"),
    ("eps0 on a utility net", lambda c: c["nets"].update(
        utility={"n_units": 30, "steps": 10, "control": "utility", "utility_gain": 1.0,
                 "utility_discount": 0.9, "eps0": 1.0}), "nets.utility.eps0: only literal"),
    # Nets that learn while acting (learning: acting, config/beyond.yaml).
    ("acting net without its closed-set net", lambda c: c["nets"].update(
        ng_acting={"n_units": 30, "steps": 100, "control": "none", "learning": "acting",
                   "eta_min": 0.05}),
     "nets.ng_acting: a net that learns while acting needs closed"),
    ("acting net compared with a net off the curve", lambda c: c["nets"].update(
        ng_acting={"n_units": 30, "steps": 100, "control": "none", "learning": "acting",
                   "closed": "mcng1_smoothed", "eta_min": 0.05}),
     "nets.ng_acting.closed: 'mcng1_smoothed' is not a net of learning_curve.nets"),
    ("acting net under the utility rule", lambda c: c["nets"].update(
        utility_acting={"n_units": 30, "steps": 100, "control": "utility",
                        "learning": "acting", "closed": "ng", "eta_min": 0.05}),
     "nets.utility_acting.control: utility needs a closed walk's weights"),
    ("calibration on a plain acting net", lambda c: c["nets"].update(
        ng_acting={"n_units": 30, "steps": 100, "control": "none", "learning": "acting",
                   "closed": "ng", "eta_min": 0.05, "calibration_steps": 500}),
     "nets.ng_acting.calibration_steps: a plain net calibrates no control"),
    ("calibration beyond the life", lambda c: c["nets"].update(
        mcng_acting={"n_units": 30, "steps": 100, "control": "literal", "learning": "acting",
                     "closed": "mcng1", "eta_min": 0.05, "calibration_steps": 10**6}),
     "nets.mcng_acting.calibration_steps: 1000000 must lie in 31"),
    ("acting setting on a closed-set net", lambda c: c["nets"]["ng"].update(eta_min=0.1),
     "nets.ng.eta_min: only acting nets use it"),
    ("curve checkpoint beyond the life", lambda c: (c["learning_curve"].update(
        steps=[10**6]), c["nets"].update(
        ng_acting={"n_units": 30, "steps": 100, "control": "none", "learning": "acting",
                   "closed": "ng", "eta_min": 0.05})),
     "learning_curve.steps[0]: 1000000 must lie in 30"),
    ("acting net on the curve's closed list", lambda c: (c["learning_curve"].update(
        nets=["ng", "ng_acting"]), c["nets"].update(
        ng_acting={"n_units": 30, "steps": 100, "control": "none", "learning": "acting",
                   "closed": "ng", "eta_min": 0.05})),
     "learning_curve.nets[1]: 'ng_acting' learns while acting"),
    ("unknown learning", lambda c: c["nets"]["ng"].update(learning="dreaming"),
     "nets.ng.learning: 'dreaming' is not one of"),
]
BAD_IDS = [kind for kind, _, _ in BAD_EDITS]

# Every kind above is refused by mcng.pipeline.config.validate_config (the unit tests check each
# one's message); the Snakefile calls it once, before any job.  That wiring -- refused on
# Snakemake's terminal, no job started, no output touched -- is checked by a full Snakemake start
# (seconds each) on one kind per layer of the validator: the schema, a value check, a check across
# sections, and the files the config names.
WORKFLOW_KINDS = ["wrong type", "unknown key", "huge Theiler window", "controlled net alone",
                  "more units than transitions", "missing scenario",
                  "scenario without a left start"]
WORKFLOW_EDITS = [dict(zip(BAD_IDS, BAD_EDITS, strict=True))[kind] for kind in WORKFLOW_KINDS]
