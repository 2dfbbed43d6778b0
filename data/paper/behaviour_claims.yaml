# The paper's behavioural claims (Villmann & Heinze, section 5.2 and the caption of Figure 3),
# as data for mcng.experiment.behaviour.claim_verdicts.
#
# The paper ran ONE trial per net and start on the real robot; its "values" below are single
# observations, not rates.  Here each claim is tested over seeds (the unit of replication: a
# seed's trials share its trained maps), each seed contributing all its trials (nominal and
# jittered starts).
#
# Fields
#   id         short name
#   section    where the paper says it
#   status     stated: the paper says it; implied: it follows from what the paper says
#   text       the paper's words (quoted; [...] marks cuts, (...) our clarification)
#   kind       rate:    the rate of a yes/no quantity against `threshold`, for every net and
#                       side listed (all must agree)
#              compare: `nets` (pooled) against `reference` (pooled), over `sides` (pooled)
#   sides      left, right (the nominal runs and their jittered starts), safe (the scenario's
#              safe_starts: free space and between obstacles; each trial as many steps as the
#              longest straight run from a safe start takes to collide, plus
#              trials.safe_margin, so that driving straight collides in every safe trial)
#   quantity   collided, reached_goal (rate or compare); for compare also a column of the
#              trial metrics: n_turns, turn_fraction, curvature (before any collision),
#              cumulative_evaluation, near_free_space_share (share of the approach's steps
#              near the hit point whose winning assembly codes free space), or onset (when the
#              avoidance starts, on the metric named by onset_metric)
#   onset_metric  (quantity onset, required there and nowhere else) which onset of the trial
#              metrics the claim is judged on, stated here before any result:
#              first_turn_step (the first turn of any kind), first_avoidance_step (the first
#              turn away from the obstacle a straight run would hit, on the first approach:
#              an isolated twitch counts), heading_onset_step (the step by which the robot has
#              turned a net behaviour.onset_turns steps away from that obstacle, turns towards
#              it cancelling turns away).  The paper's "first avoidance motion" is a motion that
#              takes the robot off the obstacle, so its claims use heading_onset_step; the
#              other two stay in the trial metrics and the behaviour tables.
#   direction  less | greater: the claimed direction of `nets` relative to `reference`
#              (compare) or of the rate relative to `threshold` (rate)
#   threshold  (rate) the rate that separates "collides" from "does not collide"
#   margin     (compare) the smallest effect that matters, on the effect's scale (rate
#              difference, or Cliff's delta in [-1, 1]); an interval that excludes every effect
#              this large in the claimed direction makes the claim "not supported"
#   paper      what the paper reports for its single trials
#
# figure3: what the paper's Figure 3 shows for each net and start (collision or pass); the
# behaviour stage counts in how many seeds the nominal trial does the same.

claims:
  - id: ng_collides_right
    status: stated
    section: "5.2; Figure 3 caption"
    text: >-
      "the system with the normal NG starts its avoidance motions too late when approaching
      the obstacle and starting from the right starting point" [...] "Although the system
      based on a NG cluster (left) suffers a collision, the executed avoidance motion in front
      of the wall is clearly visible."
    kind: rate
    quantity: collided
    nets: [ng]
    sides: [right]
    direction: greater
    threshold: 0.5
    paper: {ng_right: collision}

  - id: mcng1_avoids_right
    status: stated
    section: "5.2; Figure 3 caption"
    text: >-
      "These circles also demonstrate the successful obstacle avoidance for the chosen path by
      the mcNG1 (middle)." (the text discusses the right start)
    kind: rate
    quantity: collided
    nets: [mcng1]
    sides: [right]
    direction: less
    threshold: 0.5
    paper: {mcng1_right: no collision}

  - id: mcng1_collides_less_than_ng_right
    status: stated
    section: "5.2; Figure 3"
    text: >-
      From the right start NG collides, mcNG1 avoids the obstacle successfully (Figure 3 left
      and middle column).
    kind: compare
    quantity: collided
    nets: [mcng1]
    reference: [ng]
    sides: [right]
    direction: less
    margin: 0.1
    paper: {ng_right: collision, mcng1_right: no collision}

  - id: mcng1_avoids_earlier_than_ng_right
    status: stated
    section: "5.2"
    text: >-
      "The first avoidance motion is executed in step 11 (from start), while the system with
      mcNG1 starts avoiding in step 7 (cf. figure 3 middle)."
    kind: compare
    quantity: onset
    onset_metric: heading_onset_step
    nets: [mcng1]
    reference: [ng]
    sides: [right]
    direction: less
    margin: 0.1
    paper: {ng_right: 11, mcng1_right: 7}

  - id: mcng2_collides_both_starts
    status: stated
    section: "Figure 3 caption"
    text: >-
      "The behavior of mcNG2 (right) results in collisions during both tests due to
      exceedingly rare turning motions"
    kind: rate
    quantity: collided
    nets: [mcng2]
    sides: [left, right]
    direction: greater
    threshold: 0.5
    paper: {mcng2_left: collision, mcng2_right: collision}

  - id: mcng2_turns_rarely
    status: stated
    section: "Figure 3 caption"
    text: >-
      mcNG2 collides "due to exceedingly rare turning motions as evidenced by the high
      evaluation signals for the motor command 'straight ahead'" (compared here, as a share
      of the commands, with the other two nets)
    kind: compare
    quantity: turn_fraction
    nets: [mcng2]
    reference: [ng, mcng1]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {mcng2: rare turns}

  - id: mcng2_avoids_later_than_mcng1_right
    status: stated
    section: "5.2"
    text: >-
      "Starting from the right starting point [...] the sensorimotor assemblies representing a
      situation between two obstacles are activated during the first five steps. [...] mcNG2
      [...] uses an assembly representing free space during the following three steps. [...]
      mcNG2 is too late to initiate an avoidance movement"
    kind: compare
    quantity: onset
    onset_metric: heading_onset_step
    nets: [mcng2]
    reference: [mcng1]
    sides: [right]
    direction: greater
    margin: 0.1
    paper: {mcng1_right: 7, mcng2_right: "after step 8 (5 + 3 steps without a wall assembly)"}

  # The pooled forms mix mcNG1 and mcNG2 (which drives straight into walls); the per-net
  # rows after them are the claims proper.
  - id: controlled_less_curved
    status: stated
    section: "5.2"
    text: >-
      "In general, we have found that the motion behavior is improved if the controlled NG is
      used. Especially, the motion seems to be fewer curved as in the uncontrolled case which
      may be regarded to an 'earlier viewing' of critical situations."
    kind: compare
    quantity: curvature
    nets: [mcng1, mcng2]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {controlled: less curved}

  - id: controlled_better_evaluated
    status: stated
    section: "5.2; 6"
    text: >-
      "the motion behavior is improved if the controlled NG is used" [...] "in comparison to
      the uncontrolled NG the controlled NG shows some improvements in the resulted motion
      behavior" (measured here as the cumulative evaluation of a trial)
    kind: compare
    quantity: cumulative_evaluation
    nets: [mcng1, mcng2]
    reference: [ng]
    sides: [left, right]
    direction: greater
    margin: 0.1
    paper: {controlled: improved}

  - id: controlled_fewer_collisions
    status: stated
    section: "5.2"
    text: >-
      "Moreover, we have some indications that the controlled NG rather leads to navigation
      without collisions. However, as shown above this property can not guaranteed up to now."
    kind: compare
    quantity: collided
    nets: [mcng1, mcng2]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {ng: "a collision (right start)", mcng1: "no collision shown", mcng2: "2 of 2 trials collided"}

  # ---- one controlled net at a time

  - id: mcng1_less_curved
    status: stated
    section: "5.2"
    text: >-
      "the motion seems to be fewer curved as in the uncontrolled case" (mcNG1 alone, curvature
      before any collision)
    kind: compare
    quantity: curvature
    nets: [mcng1]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {controlled: less curved}

  - id: mcng1_better_evaluated
    status: stated
    section: "5.2; 6"
    text: >-
      "the motion behavior is improved if the controlled NG is used" (mcNG1 alone, cumulative
      evaluation of a trial)
    kind: compare
    quantity: cumulative_evaluation
    nets: [mcng1]
    reference: [ng]
    sides: [left, right]
    direction: greater
    margin: 0.1
    paper: {controlled: improved}

  - id: mcng1_fewer_collisions
    status: stated
    section: "5.2"
    text: >-
      "the controlled NG rather leads to navigation without collisions" (mcNG1 alone)
    kind: compare
    quantity: collided
    nets: [mcng1]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {ng: "a collision (right start)"}

  - id: mcng2_less_curved
    status: stated
    section: "5.2"
    text: >-
      "the motion seems to be fewer curved as in the uncontrolled case" (mcNG2 alone, curvature
      before any collision)
    kind: compare
    quantity: curvature
    nets: [mcng2]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {controlled: less curved}

  - id: mcng2_better_evaluated
    status: stated
    section: "5.2; 6"
    text: >-
      "the motion behavior is improved if the controlled NG is used" (mcNG2 alone, cumulative
      evaluation of a trial)
    kind: compare
    quantity: cumulative_evaluation
    nets: [mcng2]
    reference: [ng]
    sides: [left, right]
    direction: greater
    margin: 0.1
    paper: {controlled: improved}

  - id: mcng2_fewer_collisions
    status: stated
    section: "5.2"
    text: >-
      "the controlled NG rather leads to navigation without collisions" (mcNG2 alone)
    kind: compare
    quantity: collided
    nets: [mcng2]
    reference: [ng]
    sides: [left, right]
    direction: less
    margin: 0.1
    paper: {ng: "a collision (right start)"}

  # ---- implied and so far untested
  - id: ng_passes_left
    status: implied
    section: "Figure 3 caption"
    text: >-
      Only mcNG2 is reported to collide from the left: NG "suffers a collision" (singular, the
      right start) and "mcNG2 results in collisions during both tests", so NG passes from the
      left.
    kind: rate
    quantity: collided
    nets: [ng]
    sides: [left]
    direction: less
    threshold: 0.5
    paper: {ng_left: no collision}

  - id: mcng1_passes_left
    status: implied
    section: "Figure 3 caption"
    text: >-
      "the successful obstacle avoidance for the chosen path by the mcNG1"; only mcNG2 collides
      in both tests, so mcNG1 passes from the left.
    kind: rate
    quantity: collided
    nets: [mcng1]
    sides: [left]
    direction: less
    threshold: 0.5
    paper: {mcng1_left: no collision}

  - id: safe_situations_collision_free
    status: stated
    section: "5.2"
    text: >-
      "all systems are able to navigate without collisions in safe situations such as between
      obstacles or free space (not depicted)" (trials from the scenario's safe starts, each as
      long as the longest straight run from a safe start takes to collide plus
      trials.safe_margin steps, so that a net which keeps straight collides within every safe
      trial; "without collisions" read as a collision rate below 0.1, every net)
    kind: rate
    quantity: collided
    nets: [ng, mcng1, mcng2]
    sides: [safe]
    direction: less
    threshold: 0.1
    paper: {all: "no collisions (not depicted)"}

  - id: mcng2_codes_the_wall_as_free_space_right
    status: stated
    section: "5.2"
    text: >-
      "both the normal NG and mcNG1 are able to represent the approaching wall on the right,
      mcNG2 does not have a sensorimotor assembly representing this situation and, uses an
      assembly representing free space during the following three steps" (share of the
      approach's steps near the obstacle whose winning assembly codes free space)
    kind: compare
    quantity: near_free_space_share
    nets: [mcng2]
    reference: [ng, mcng1]
    sides: [right]
    direction: greater
    margin: 0.1
    paper: {mcng2_right: "free-space assembly for 3 steps near the wall", ng_right: wall
            assembly, mcng1_right: wall assembly}

figure3:
  ng: {left: pass, right: collision}
  mcng1: {left: pass, right: pass}
  mcng2: {left: collision, right: collision}
