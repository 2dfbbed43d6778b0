# Paper-scale defaults of the mcng replication (Villmann & Heinze).
# Edit a value and `snakemake -j2` reruns exactly the stages that depend on it.
# Every key is checked against workflow/schemas/config.schema.yaml when the workflow loads.

# Independent replications: each seed has its own random walk, gases, sensorimotor learning
# and trials. The paper's single run corresponds to the figures of the first seed. Ten seeds
# make a verdict decidable where the effect is the paper's size (the seed is the unit of
# replication of every behavioural test: with n seeds the smallest one-sided p-value is 2^-n).
seeds: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]

# Arena, obstacles, start poses and goal lines (metres, radians, counterclockwise).
scenario: data/scenarios/paper.yaml   # the old, crowded arena: --configfile config/cramped.yaml

robot:                       # Khepera I
  body_diameter: 0.055       # m
  wheel_base: 0.053          # m
  turn_deg: 12.0             # the paper's commands: turn -12 (left), 0, +12 (right) degrees ...
  step_length: 0.021         # ... then move 2.1 cm

camera:                      # omnidirectional (catadioptric) camera on top of the robot
  image_size: 96             # side of the square omnidirectional image, pixels
  n_azimuth: 180             # panorama columns after the polar transformation
  n_radius: 24               # panorama rows (elevation)
  height: 0.05               # m above the floor
  elevation_min_deg: -35.0   # lowest elevation the mirror sees (image centre)
  elevation_max_deg: 25.0    # highest elevation (image rim)
  max_range: 0.6             # m; farther obstacles are not rendered (fog)
  noise_std: 4.0             # Gaussian pixel noise, 0..255 scale
  lighting_jitter: 0.15      # per-frame relative brightness variation (+-)
  # 8 receptive fields on the blue-yellow map: azimuth of the centre relative to the heading
  # (degrees, counterclockwise, 0 = ahead) and angular width. 4 small in front, 4 large at
  # the sides and the back, together covering the full circle.
  receptive_fields:
    - {azimuth_deg: 22.5, width_deg: 15.0}
    - {azimuth_deg: 7.5, width_deg: 15.0}
    - {azimuth_deg: -7.5, width_deg: 15.0}
    - {azimuth_deg: -22.5, width_deg: 15.0}
    - {azimuth_deg: -67.5, width_deg: 75.0}
    - {azimuth_deg: -142.5, width_deg: 75.0}
    - {azimuth_deg: 142.5, width_deg: 75.0}
    - {azimuth_deg: 67.5, width_deg: 75.0}

reward:                      # the evaluation signal
  straight: 1.0
  turn: 0.5
  collision: -1.0

collect:
  transitions: 19535         # random motor commands per seed (the paper's 19 535)
  respawn_after: 3           # consecutive collisions after which the robot is put at a fresh
                             # random free pose (an experimenter lifting it off a wall); null:
                             # never, and a random walk then spends most steps against walls

dimension:                   # Grassberger-Procaccia correlation dimension of the sensory vectors
  max_points: 5000           # random subsample for the pair distances
  n_radii: 40
  theiler_window: 10         # pairs closer than this in time are excluded (a random walk is a flow)

gas:                         # shared Neural Gas settings; any of them may be overridden per net
  lambda_initial: 15.0       # neighbourhood range, decays exponentially to lambda_final
  lambda_final: 0.01         # the customary end of the schedule, as the paper's method is run;
                             # the smoothed nets override it (see nets: below)
  eps_initial: 0.5           # learning rate, decays exponentially to eps_final
  eps_final: 0.005
  eps_max: 0.9               # upper bound of the controlled local learning rate
  entropy_checkpoints: 50    # how often the winner entropy is traced during training
  eps0: 1.0                  # literal rule only: eps_0(t) = eps0 * eps(t) / B0^m, B0 the median
                             # bracket 1/(dt * |v - w_s|^d) of the initial code book with dt = N,
                             # so 1 makes the median local rate equal eps(t) at the start

# The clusterers. control: none (plain NG), literal (eq. 4.9 as the paper writes it: one sample
# of dt_s and |v - w_s|^d) or smoothed (our scale-free estimator: per-neuron moving averages
# relative to their geometric mean). Controlled nets use m = 2 / d_GP unless they set m.
# mcng1 and mcng2 are the paper's nets (Table 1, Figures 2 and 3) under the paper's rule; the
# smoothed nets end the neighbourhood at lambda_final = 1, because with lambda -> 0 that
# estimator lets the control fade (the magnification check measures both rules at both ends).
#
# perfect is no clusterer but the control (map: perfect; mcng.learning.perfect_map): its
# situation is read from the true geometry at the robot's pose, the free run of the robot's disc
# along a few directions (turns of robot.turn_deg relative to the heading) binned at edges in
# steps of robot.step_length, so that it decides for each command whether its next step
# collides (the edge at 1 step and the directions -1, 0, 1), and along which headings a straight
# run stays clear for the planner's horizon (the edge at sensorimotor.depth, the directions as
# far as depth - 1 turns take the heading). 3^5 = 243 situations. It learns and is tried like
# the nets, on the same transitions; it has no gas, so no Table 1 row and no units to place.
nets:
  ng:             {n_units: 30, steps: 117210, control: none}
  mcng1:          {n_units: 30, steps: 117210, control: literal}
  mcng2:          {n_units: 30, steps: 390700, control: literal}
  mcng1_smoothed: {n_units: 30, steps: 117210, control: smoothed, lambda_final: 1.0}
  mcng2_smoothed: {n_units: 30, steps: 390700, control: smoothed, lambda_final: 1.0}
  perfect:        {map: perfect, turns: [-4, -1, 0, 1, 4], edges_steps: [1, 5]}

sensorimotor:
  online_steps: 6000         # steps in the simulator after the random transitions
  policy: exploration        # exploration (least-tried command) or reactive
  depth: 9                   # anticipation depth: hypothetical sequences of this many steps are
                             # cumulated (1 = the one-step reactive rule of the paper's footnote).
                             # Fixed by the planner criterion, a rule on the scene alone: the
                             # smallest depth at which a planner with the simulator as its model
                             # collides from no start the trials use that can be passed
                             # (mcng.experiment.planner_criterion; docs/method.md). Edit the
                             # scenario, robot, reward, discount, trials or seeds and the
                             # criterion may move: tests/unit/test_planner_criterion.py says so.
  discount: 0.9              # weight of later steps in a hypothetical sequence

trials:
  max_steps: 150             # a trial ends at a collision, the far end, or this many steps
  safe_margin: 10            # trials from the scenario's safe_starts (free space, between
                             # obstacles) run as many steps as the longest straight run from a
                             # safe start takes to collide (47 in paper.yaml), plus this many: a
                             # net that keeps straight collides in every safe trial, also one
                             # whose few turns delay the collision by up to 10 steps (21 cm)
  jitter:                    # further trials from perturbed starts, for statistics
    per_side: 20
    position_std: 0.02       # m
    heading_std_deg: 5.0

situations:                  # the sensory statistics of the random walks (mcng.experiment.situations)
  near: 0.05                 # m from the robot's edge to the nearest surface: a near (critical) view
  far: 0.10                  # m: beyond this from everything, the robot is clearly in free space
  ahead_deg: 45.0            # a near obstacle within this angle of the heading is "ahead"
  histogram_edges: [0.0, 0.01, 0.02, 0.05, 0.10, 0.20, 0.40]   # m; the last bin is open

behaviour:                   # the representation along a trial (the paper's account of mcNG2)
  near: 0.10                 # m: a step is "near" the approached obstacle within this distance
                             # of the point a straight run from the start would hit
  free_space_front_max: 0.3  # an assembly codes free space if the mean of its prototype's
                             # front receptive fields (|azimuth| < 45 deg) is below this
  onset_turns: 3             # the heading-based onset of an avoidance: the step by which the robot
                             # has turned a net this many steps (36 deg) away from the obstacle
                             # ahead. From the left start 3 turns begun at step 7 clear C1, 2
                             # do not (one never does): a twitch is not yet an avoidance

magnification:               # the theory check on inputs of known density (no robot data)
  replicates: 3              # seeds per case, for the spread; the schedule is gas: above
  controls: [literal, smoothed]   # every case runs under each rule ...
  lambda_finals: [0.01, 1.0]      # ... and with each end of the neighbourhood schedule
  cases:                     # input dimension, control exponent m (0 = plain NG), size, steps
    - {dim: 1, m: 0.0, n_units: 30, steps: 900000}
    - {dim: 1, m: 1.0, n_units: 30, steps: 900000}
    - {dim: 1, m: 2.0, n_units: 30, steps: 900000}
    - {dim: 2, m: 0.0, n_units: 60, steps: 600000}
    - {dim: 2, m: 1.0, n_units: 60, steps: 600000}

learning_curve:              # read only when a net learns while acting (config/beyond.yaml)
  steps: [1000, 2000, 4000, 8000]   # steps lived at which every net is tried, besides the random
                             # walk's end (collect.transitions) and the whole life (+ online_steps)
  nets: [ng, mcng1, mcng2, perfect] # the closed-set nets of the curve, beside every acting net

sweep:                       # the neuron-count sweep (config/sweep-neurons.yaml sets it)
  n_units: []                # e.g. [10, 20, 50, 80]: each net is also trained with these sizes
  nets: all                  # or a list of configured nets, e.g. [ng, mcng2]: a plain net of
                             # each size is needed, for the sensory statistics' comparison
