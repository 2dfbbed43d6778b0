# The declared schema of the output tables under reports/tables/, checked by mcng.report.checks
# (`python -m mcng.report.checks reports/tables workflow/schemas/tables.yaml`) in the tests and CI.
# Types: int, float, bool, str; a trailing ? allows empty cells (NaN).
tables:
  entropy:            # Table 1, one row per controlled net
    columns:
      n_units: int
      steps: int
      net_ng: str?
      entropy_ng_mean: float?
      entropy_ng_sd: float?
      net_controlled: str
      control: str
      lambda_final: float
      m_mean: float
      entropy_controlled_mean: float
      entropy_controlled_sd: float?
      entropy_controlled_min: float
      entropy_controlled_max: float
      h_max: float
      paper_entropy_ng: float?
      paper_entropy_controlled: float?
      capped_fraction_mean: float
      n_seeds: int
      compared_with: str?
      seeds_controlled_above: int
  entropy_by_seed:
    columns:
      seed: int
      net: str
      n_units: int
      steps: int
      control: str
      lambda_final: float
      m: float
      d_gp: float?
      entropy: float
      h_max: float
      capped_fraction: float
      rate_ratio: float
  magnification:
    columns:
      dim: int
      control: str
      m: float
      n_units: int
      steps: int
      lambda_final: float
      alpha_theory: float
      alpha_measured: float?   # empty where every replicate diverged (no cap only)
      alpha_std: float
      entropy: float
      entropy_max: float
      replicates: int
      capped_fraction: float
      units_fitted: float
      diverged: int
  behaviour:          # one row per net and start side: means of per-seed rates, intervals over seeds
    columns:
      net: str
      side: str
      n_trials: int
      n_seeds: int
      collisions: int
      collision_rate: float
      collision_low: float?
      collision_high: float?
      goals: int
      goal_rate: float
      goal_low: float?
      goal_high: float?
      median_first_avoidance_step: float?
      n_never_avoided: int
      median_first_turn_step: float?
      median_heading_onset_step: float?
      n_no_heading_onset: int
      mean_n_turns: float
      mean_curvature: float?
      mean_cumulative_evaluation: float
      mean_near_free_space_share: float?
  behaviour_by_seed:  # the same per net, start side and seed
    columns:
      net: str
      side: str
      seed: int
      n_trials: int
      collisions: int
      collision_rate: float
      collision_low: float
      collision_high: float
      goals: int
      goal_rate: float
      goal_low: float
      goal_high: float
      median_first_avoidance_step: float?
      n_never_avoided: int
      median_first_turn_step: float?
      median_heading_onset_step: float?
      n_no_heading_onset: int
      mean_n_turns: float
      mean_curvature: float?
      mean_cumulative_evaluation: float
      mean_near_free_space_share: float?
  claims:             # every stage's verdicts on the paper's claims (mcng.experiment.verdicts)
    columns:
      source: str
      id: str
      section: str
      status: str
      claim: str
      paper: str?
      test: str?
      unit: str
      unit_count: int
      group: str?
      reference: str?
      observed: str
      effect: float?
      effect_low: float?
      effect_high: float?
      p_value: float?     # one-sided, raw
      family: str?        # the claims Holm's correction runs over (empty: a family of one)
      p_adjusted: float?  # Holm-adjusted over the family; the verdict is decided on it
      verdict: str
      detectable_effect: float?  # "not decidable" only: effect (distance from the null) detected at 80 % power
      seeds_needed: float?       # "not decidable" only: seeds the observed effect needs at 80 % power
  figure3_counts:     # the paper's single trials: in how many seeds a net does what Figure 3 shows
    columns:
      net: str
      side: str
      paper: str
      seeds_as_paper: int
      n_seeds: int
      summary: str
  planner_criterion:  # the planner's depth by the rule on the scene: one row per depth and start side
    columns:
      depth: int
      side: str
      trials: int
      lost_starts: int
      collisions: int
      avoidable_collisions: int
      goals_reached: int
      nominal_collided: bool
  trial_metrics:      # one row per trial
    columns:
      net: str
      side: str
      seed: int
      start: int
      collided: bool
      reached_goal: bool
      steps: int
      first_turn_step: float?
      first_avoidance_step: float?
      heading_onset_step: float?    # the step by which it turned behaviour.onset_turns away
      n_turns: int
      turn_fraction: float?
      path_length: float
      curvature: float?
      cumulative_evaluation: float
      approached: str?
      straight_steps: float?
      hit: str?
      near_steps: int?
      near_free_space_share: float?
  sweep:              # the neuron-count sweep (only in runs with sweep.n_units set)
    optional: true
    columns:
      net: str
      n_units: int
      sweep_net: str
      n_seeds: int
      entropy_mean: float
      entropy_sd: float?
      h_max: float
      entropy_fraction: float
      n_trials: int
      collisions: int
      collision_rate: float
      collision_low: float
      collision_high: float
      goal_rate: float
  sensitivity:        # the sensitivity run (only with config/sensitivity.yaml): per claim and
    optional: true    # variant (the default's rows as variant "default"), the claims table's cells
    columns:
      id: str
      source: str
      claim: str
      axis: str?        # empty for the default
      variant: str
      setting: str?     # the variant's overlay in words; empty for the default
      verdict: str
      effect: float?
      effect_low: float?
      effect_high: float?
      p_value: float?
  sensitivity_summary:  # per claim: robust (the same verdict in every variant) or what flips it
    optional: true
    columns:
      id: str
      source: str
      claim: str
      default_verdict: str
      n_variants: int
      robust: bool
      flipped_by: str?
      flipping_axes: str?
      summary: str
  contrast:           # the contrast over the planner (only with a sensitivity.grid, config/
    optional: true    # contrast.yaml): per grid variant, side and controlled net against its plain
    columns:          # net, the seed-paired difference in collision rate
      variant: str
      x_key: str        # the grid's first axis's config key (the figure's x)
      x: float
      line_key: str     # the second axis's (the figure's lines)
      line: float
      side: str
      net: str
      reference: str
      n_seeds: int
      net_rate: float
      reference_rate: float
      difference: float   # mean over seeds of net's rate less reference's
      low: float?
      high: float?
      p_value: float?     # one-sided: the net collides less
      verdict: str
      below_zero: bool    # the interval lies below zero
      above_zero: bool    # the interval lies above zero
      p_adjusted: float?  # Holm over the row's line (its pair, side and line value)
      verdict_adjusted: str
  contrast_summary:   # per difference, side and line: where the claim holds (the range of x)
    optional: true
    columns:
      net: str
      reference: str
      side: str
      line_key: str
      line: float
      x_key: str
      n_points: int
      holds_at: str?      # the x values with the interval below zero, e.g. "3–8, 10"
      n_holds: int
      reversed_at: str?   # the x values with the interval above zero
      supported_adjusted_at: str?  # the x values supported after Holm over the line
      range_x: str        # the test over the range: each seed's difference averaged over x
      range_seeds: int
      range_difference: float
      range_low: float?
      range_high: float?
      range_p_value: float?
      range_p_adjusted: float?     # Holm over every line of every pair and side
      range_verdict: str
      summary: str
  learning_curves:    # only with acting nets (learning: acting): per net, checkpoint of the steps
    optional: true    # lived and side (left, right, both pooled), means over seeds with intervals
    columns:
      net: str
      learning: str       # "closed set" or "while acting"
      closed: str?        # an acting net's closed-set counterpart
      steps: int          # environment steps lived when the net was frozen and tried
      side: str
      seeds: int
      trials: int
      collisions: int
      collision_rate: float   # mean over seeds of the per-seed rate
      collision_low: float?
      collision_high: float?
      entropy: float?     # winner entropy on the seed's random walk; empty for a perfect map
      entropy_low: float?
      entropy_high: float?
      lived_collisions: float   # mean over seeds of the collisions during the steps lived
      difference: float?  # acting nets: mean seed-paired rate difference, acting less closed
      difference_low: float?
      difference_high: float?
      closed_set_end: int # the random walk's transitions: where a closed set is complete
  learning_steps:     # only with acting nets: per acting net and seed, the steps to reach the
    optional: true    # closed net's full-life collision rate + 0.1 (the claim's per-seed value)
    columns:
      net: str
      closed: str
      seed: int
      full_life_steps: int
      closed_full_life_rate: float
      target: float
      steps_closed: float
      steps_acting: float     # twice the last checkpoint when never reached (censored)
      acting_censored: bool
      log2_ratio: float       # log2(steps_closed / steps_acting): > 0, the acting net sooner
  constants_theory:   # the constants map (only with sensitivity.constants, config/constants.yaml):
    optional: true    # per point and controlled case of the theory check, the literal rule
    columns:
      point: str
      eps0: float
      eps_max: float?   # empty: no cap
      cap: str
      lambda_final: float
      dim: int
      m: float
      alpha_theory: float
      alpha_measured: float?   # empty where every replicate diverged
      alpha_std: float
      alpha_error: float?
      meets_theory: bool
      entropy: float
      entropy_max: float
      capped_fraction: float
      replicates: int
      diverged: int
  constants_robot:    # per point and literal net on the robot's data, over seeds
    optional: true
    columns:
      point: str
      eps0: float
      eps_max: float?
      cap: str
      lambda_final: float
      net: str
      steps: int
      n_seeds: int
      entropy: float
      entropy_sd: float?
      entropy_min: float
      entropy_max_seed: float
      h_max: float
      paper_entropy: float?
      paper_in_range: bool
      plain_net: str
      plain_entropy: float?   # empty where no plain net has the same steps (mcng2)
      capped_fraction: float
      unit_share_near: float
      plain_unit_share_near: float
      data_share_near: float
      median_unit_clearance: float
  constants_trace:    # per point, literal net and checkpoint: the winner entropy over seeds
    optional: true
    columns:
      point: str
      eps0: float
      eps_max: float?
      cap: str
      lambda_final: float
      net: str
      step: int
      entropy: float
      entropy_sd: float?
      n_seeds: int
  constants_summary:  # the map's questions and their generated answers
    optional: true
    columns:
      question: str
      answer: str
  sensory:            # per seed's random walk: near, far, collisions, kinds of situation
    columns:
      seed: int
      scenario: str
      frames: int
      near_share: float
      far_share: float
      collision_share: float
      share_free_space: float
      share_obstacle_ahead: float
      share_obstacle_at_the_side: float
      share_wall: float
  clearance_histogram:  # share of all seeds' frames per clearance bin (the last bin open)
    columns:
      clearance_low: float
      clearance_high: float
      share: float
  representation_by_seed:  # per net and seed: where the prototypes sit on the clearance scale
    columns:
      net: str
      seed: int
      n_units: int
      units_near: int
      unit_share_near: float
      data_share_near: float
      median_unit_clearance: float?
      qe_near: float?
      qe_free: float?
  representation:     # per net over seeds, with the verdict on "more units on rare views"
    columns:
      net: str
      seeds: int
      units_near: int
      units: int
      unit_share_near: float
      data_share_near: float
      median_unit_clearance: float?
      qe_near: float?
      qe_free: float?
      reference: str?
      observed: str?
      test: str?          # the statistic: per-seed share difference, sign-flip test over seeds
      effect: float?      # mean over seeds of the per-seed share difference, net minus reference
      effect_low: float?
      effect_high: float?
      p_value: float?
      verdict: str?
      p_adjusted: float?  # Holm over the claims of the net's family
      detectable_effect: float?  # "not decidable" only: effect detected at 80 % power
      seeds_needed: float?       # "not decidable" only: seeds the observed effect needs
