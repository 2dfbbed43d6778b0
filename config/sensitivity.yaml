# The sensitivity run: do the verdicts survive the choices the paper leaves open?
#   snakemake -j2 --configfile config/sensitivity.yaml
# An overlay of config/config.yaml (it combines with the others, e.g. config/small.yaml first).
# Each axis is one open choice; each of its variants an overlay of config keys merged onto the
# run's config, varied one axis at a time around the default (not every combination). A variant
# reruns only the stages that read what it changes and reuses the default's other results
# (mcng.pipeline.sensitivity): a depth variant runs only its trials; a reward variant its sensorimotor
# learning and trials, but the learning replays the default's recorded online steps under its
# own reward instead of simulating them (under the exploration policy the path does not depend
# on the reward; a reactive run's reward variant simulates); the policy variant its sensorimotor
# learning (simulated) and trials; the cramped world everything. Its results are under
# data/sensitivity/<variant>/, and the report gains a section with every claim's verdict per
# variant (reports/tables/sensitivity.csv, sensitivity_summary.csv).
# Where the product of two choices is the question, a grid names it (sensitivity.grid;
# config/contrast.yaml: the anticipation depth by the collision penalty).
#
# The control rule's form (the paper's literal eq. 4.9 against our smoothed estimator) is an
# axis the default run already covers: the literal nets (mcng1, mcng2) and the smoothed ones
# (mcng1_smoothed, mcng2_smoothed) are trained side by side on the same data, and every claim
# about a controlled net is judged for each (entropy, representation), so it is not repeated
# here. The number of neurons is config/sweep-neurons.yaml's (the two do not combine).
sensitivity:
  axes:
    # The anticipation depth of the trials (default 9, the planner criterion's: docs/method.md):
    # the paper's footnote rule is one step.
    depth:
      depth1: {sensorimotor: {depth: 1}}
      depth3: {sensorimotor: {depth: 3}}
      depth8: {sensorimotor: {depth: 8}}
    # The evaluation signal's values (default straight 1, turn 0.5, collision -1): with 0.5 a
    # depth-5 planner prefers "four straight, then collide" to "three turns, then two straight"
    # (the default depth 9 is fixed under the default signal: a reward variant may move the
    # planner criterion's depth, and its report says so).
    # This axis and the next reuse the default's walks and gases and replay its online steps
    # (mcng.pipeline.stages.REPLAYABLE).
    turn_reward:
      turn0.8: {reward: {turn: 0.8}}
    collision_reward:
      collision-5: {reward: {collision: -5.0}}
    # The online learning's policy (default exploration: the least-tried command).
    online_policy:
      reactive: {sensorimotor: {policy: reactive}}
    # The world (default data/scenarios/paper.yaml): what config/cramped.yaml sets.
    scenario:
      cramped: {scenario: data/scenarios/cramped.yaml}
