$schema: "https://json-schema.org/draft/2020-12/schema"
title: mcng pipeline configuration
description: >
  The configuration of the mcng replication (config/config.yaml and overlays such as
  config/small.yaml). Every key is required and no other key is allowed, so a typo fails at
  once with the name of the key.
type: object
additionalProperties: false
required: [seeds, scenario, robot, camera, reward, collect, dimension, gas, nets, sensorimotor, trials,
           situations, behaviour, magnification, sweep, learning_curve]

$defs:
  positive_number: {type: number, exclusiveMinimum: 0}
  rate: {type: number, exclusiveMinimum: 0, maximum: 1}

properties:
  seeds:
    description: independent replications; each is a wildcard value in the paths
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 0, maximum: 4294967295}

  scenario:
    description: path of the scenario YAML, relative to the working directory
    type: string
    minLength: 1

  robot:
    type: object
    additionalProperties: false
    required: [body_diameter, wheel_base, turn_deg, step_length]
    properties:
      body_diameter: {type: number, minimum: 0.01, maximum: 0.5}
      wheel_base: {type: number, minimum: 0.01, maximum: 0.5}
      turn_deg: {type: number, exclusiveMinimum: 0, maximum: 90}
      step_length: {type: number, exclusiveMinimum: 0, maximum: 0.2}

  camera:
    type: object
    additionalProperties: false
    required: [image_size, n_azimuth, n_radius, height, elevation_min_deg, elevation_max_deg,
               max_range, noise_std, lighting_jitter, receptive_fields]
    properties:
      # Even: a frame then draws its noise as whole 64-bit outputs (mcng.world.camera).
      image_size: {type: integer, minimum: 16, maximum: 1024, multipleOf: 2}
      n_azimuth: {type: integer, minimum: 16, maximum: 3600}
      n_radius: {type: integer, minimum: 4, maximum: 512}
      height: {type: number, exclusiveMinimum: 0, maximum: 1}
      elevation_min_deg: {type: number, minimum: -89, maximum: 0}
      elevation_max_deg: {type: number, minimum: 0, maximum: 89}
      max_range: {type: number, exclusiveMinimum: 0, maximum: 10}
      noise_std: {type: number, minimum: 0, maximum: 64}
      lighting_jitter: {type: number, minimum: 0, maximum: 0.9}
      receptive_fields:
        type: array
        minItems: 8
        maxItems: 8
        items:
          type: object
          additionalProperties: false
          required: [azimuth_deg, width_deg]
          properties:
            azimuth_deg: {type: number, minimum: -180, maximum: 180}
            width_deg: {type: number, exclusiveMinimum: 0, maximum: 360}

  reward:
    type: object
    additionalProperties: false
    required: [straight, turn, collision]
    properties:
      straight: {type: number}
      turn: {type: number}
      collision: {type: number, exclusiveMaximum: 0}

  collect:
    type: object
    additionalProperties: false
    required: [transitions, respawn_after]
    properties:
      transitions: {type: integer, minimum: 100, maximum: 10000000}
      respawn_after: {type: [integer, "null"], minimum: 1}

  dimension:
    type: object
    additionalProperties: false
    required: [max_points, n_radii, theiler_window]
    properties:
      max_points: {type: integer, minimum: 100, maximum: 50000}
      n_radii: {type: integer, minimum: 8, maximum: 500}
      theiler_window: {type: integer, minimum: 0}

  gas:
    type: object
    additionalProperties: false
    required: [lambda_initial, lambda_final, eps_initial, eps_final, eps_max, entropy_checkpoints]
    properties: &gas_settings
      lambda_initial: {$ref: "#/$defs/positive_number", description: initial neighbourhood range}
      lambda_final: {$ref: "#/$defs/positive_number", description: final neighbourhood range}
      eps_initial: {$ref: "#/$defs/rate", description: initial learning rate}
      eps_final: {$ref: "#/$defs/rate", description: final learning rate}
      eps_max:
        description: >
          upper bound of the controlled learning rate; null for none (eq. 4.9 as written: the
          rate may then exceed 1 and carry a prototype past its input)
        oneOf:
          - {$ref: "#/$defs/rate"}
          - {type: "null"}
      entropy_checkpoints: {type: integer, minimum: 0, maximum: 10000}
      eps0:
        description: >
          the literal rule's epsilon_0(t) relative to its calibrated value (1: the median local
          rate of the initial code book equals eps(t)); used by literal nets only
        type: number
        exclusiveMinimum: 0
        maximum: 1000

  nets:
    description: the situation maps; names become the {net} wildcard
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z][a-z0-9_]*$"}
    additionalProperties:
      type: object
      properties:
        map:
          description: what the net's situations are (mcng.learning.kinds.MAP_KINDS)
          enum: [gas, perfect]
      allOf:
        # A Neural Gas unless it sets map: perfect; an unknown kind is the enum's to refuse.
        - if: {required: [map], properties: {map: {const: perfect}}}
          then:
            description: >
              the perfect-map control (mcng.learning.perfect_map): situations read from the
              true geometry at the robot's pose, no gas
            additionalProperties: false
            required: [map, turns, edges_steps]
            properties:
              map: {const: perfect}
              turns:
                description: >
                  directions of the free runs relative to the heading, in turns of
                  robot.turn_deg (counterclockwise; 1 is where the left command moves)
                type: array
                minItems: 1
                maxItems: 8
                uniqueItems: true
                items: {type: integer, minimum: -15, maximum: 15}
              edges_steps:
                description: increasing bin edges of a free run, in steps of robot.step_length
                type: array
                minItems: 1
                maxItems: 4
                items: {type: number, exclusiveMinimum: 0, maximum: 100}
        # Without map, or with map: gas.
        - if: {properties: {map: {const: gas}}}
          then:
            additionalProperties: false
            required: [n_units, steps, control]
            properties:
              <<: *gas_settings
              map: {const: gas}
              n_units: {type: integer, minimum: 2, maximum: 1000}
              steps: {type: integer, minimum: 1, maximum: 100000000}
              control:
                description: >
                  the net's rule, a kind of mcng.learning.kinds.NET_KINDS (none = plain NG;
                  literal = eq. 4.9; smoothed = ours; utility = NG weighted by the utility of
                  the action, mcng.learning.utility)
                enum: [none, literal, smoothed, utility]
              utility_gain:
                description: >
                  utility nets only: a frame's weight is 1 + utility_gain *
                  utility_discount^(steps to the walk's next collision)
                type: number
                minimum: 0
                maximum: 1000
              utility_discount:
                description: utility nets only, the weight's discount per step ahead
                type: number
                exclusiveMinimum: 0
                maximum: 1
              learning:
                description: >
                  where the map is learned: closed (default; on the seed's random walk) or
                  acting (from the net's own views while it acts, mcng.learning.acting; its
                  steps are then the views over which lambda and eps decay)
                enum: [closed, acting]
              closed:
                description: acting nets only, the closed-set net of the learning curve it is compared with
                type: string
              eta_min:
                description: >
                  acting nets only, the floor of the sensorimotor weights' learning rates: a
                  transition is forgotten at this rate per later visit, as the units move
                type: number
                exclusiveMinimum: 0
                maximum: 1
              calibration_steps:
                description: >
                  controlled acting nets only, the first views d_GP (and eq. 4.9's scale) is
                  estimated on before the control is switched on
                type: integer
                minimum: 2
                maximum: 10000000
              m:
                description: explicit control exponent; default 2 / d_GP (not with control none)
                type: number
                exclusiveMinimum: -1
                maximum: 10

  sensorimotor:
    type: object
    additionalProperties: false
    required: [online_steps, policy, depth, discount]
    properties:
      online_steps: {type: integer, minimum: 0, maximum: 10000000}
      policy: {enum: [exploration, reactive]}
      depth: {type: integer, minimum: 1, maximum: 20}
      discount: {type: number, exclusiveMinimum: 0, maximum: 1}

  trials:
    type: object
    additionalProperties: false
    required: [max_steps, safe_margin, jitter]
    properties:
      max_steps: {type: integer, minimum: 1, maximum: 100000}
      # Steps beyond the longest straight run from a safe start (mcng.experiment.approach).
      safe_margin: {type: integer, minimum: 0, maximum: 100000}
      jitter:
        type: object
        additionalProperties: false
        required: [per_side, position_std, heading_std_deg]
        properties:
          per_side: {type: integer, minimum: 0, maximum: 10000}
          position_std: {type: number, minimum: 0, maximum: 0.2}
          heading_std_deg: {type: number, minimum: 0, maximum: 90}

  situations:
    description: the sensory statistics of the random walks (clearance and kinds of situation)
    type: object
    additionalProperties: false
    required: [near, far, ahead_deg, histogram_edges]
    properties:
      # near must be below far (mcng.pipeline.config.cross_key_problems checks it).
      near: {type: number, exclusiveMinimum: 0, maximum: 1}
      far: {type: number, exclusiveMinimum: 0, maximum: 2}
      ahead_deg: {type: number, exclusiveMinimum: 0, maximum: 180}
      histogram_edges:
        description: the clearance bins' edges (m), strictly increasing (checked there too)
        type: array
        minItems: 2
        items: {type: number, minimum: 0, maximum: 10}
  behaviour:
    description: how the behaviour stage reads the representation along a trial
    type: object
    additionalProperties: false
    required: [near, free_space_front_max, onset_turns]
    properties:
      near: {type: number, exclusiveMinimum: 0, maximum: 1}
      free_space_front_max: {type: number, exclusiveMinimum: 0, maximum: 1}
      # A net turn of 15 steps (180 degrees) already points the robot back where it came from.
      onset_turns: {type: integer, minimum: 1, maximum: 15}

  magnification:
    description: the check of the magnification theory on inputs of known density
    type: object
    additionalProperties: false
    required: [replicates, controls, lambda_finals, cases]
    properties:
      replicates: {type: integer, minimum: 1, maximum: 100}
      controls:
        description: the control rules measured; every case runs under each
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [literal, smoothed]}
      lambda_finals:
        description: the final neighbourhood ranges; every case runs with each
        type: array
        minItems: 1
        uniqueItems: true
        items: {$ref: "#/$defs/positive_number"}
      cases:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [dim, m, n_units, steps]
          properties:
            dim: {enum: [1, 2]}
            m: {type: number, exclusiveMinimum: -1, maximum: 10}
            n_units: {type: integer, minimum: 5, maximum: 1000}
            steps: {type: integer, minimum: 1000, maximum: 100000000}

  sweep:
    description: >
      the neuron-count sweep; every net of `nets` is also trained with each of these numbers
      of neurons (as {net}_n{N}); an empty list runs the configured nets only
    type: object
    additionalProperties: false
    required: [n_units]
    properties:
      n_units:
        type: array
        uniqueItems: true
        items: {type: integer, minimum: 2, maximum: 1000}
      nets:
        description: >
          the configured nets the sweep trains at the other sizes: all of them (the default),
          or a list such as [ng, mcng2], the net the paper's question is about and the plain
          net it is compared with
        oneOf:
          - {const: all}
          - {type: array, minItems: 1, uniqueItems: true, items: {type: string}}

  learning_curve:
    description: >
      the collision rate and winner entropy against the steps lived, read only when a net
      learns while acting (config/beyond.yaml): every acting net and these closed-set nets are
      tried at these steps, at the random walk's end and at the whole life
    type: object
    additionalProperties: false
    required: [steps, nets]
    properties:
      steps:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 2, maximum: 100000000}
      nets:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string}

  sensitivity:
    description: >
      the sensitivity run (config/sensitivity.yaml sets it; optional): named axes, each with
      named variants, each variant an overlay of config keys merged onto this config (one axis
      at a time around the default), and a grid (the product of two axes). A variant's merged
      config is checked like this one, its problems named under
      sensitivity.axes.<axis>.<variant>.
    type: object
    additionalProperties: false
    properties:
      axes:
        type: object
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties:
          type: object
          # A variant's name is a path component (data/sensitivity/<variant>/) and a wildcard.
          propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"}
          additionalProperties: {type: object}
      grid:
        description: >
          the product of two axes (config/contrast.yaml sets it): each axis a name with one
          config key (dotted, sensorimotor.depth) and its values; one variant per combination,
          named <axis><value>_<axis><value> (depth3_collision-5), checked like an axis's
          variant, its problems named under sensitivity.grid.<variant>. The first axis is the
          contrast figure's x, the second its lines.
        type: object
        minProperties: 2
        maxProperties: 2
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties:
          type: object
          minProperties: 1
          maxProperties: 1
          propertyNames: {pattern: "^[A-Za-z0-9_]+(\\.[A-Za-z0-9_]+)*$"}
          additionalProperties:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: number}
      constants:
        description: >
          the map of the literal control rule's constants (config/constants.yaml sets it): a
          grid of one to three axes, each a name with one gas key (gas.eps0, gas.eps_max, null
          for no cap, or gas.lambda_final) and its values; one variant per combination, named
          as the grid's (eps0_0.1_cap0.5_lf0.01), its merged config checked like any variant's,
          its problems named under sensitivity.constants.<variant>. A variant trains the literal
          nets and their plain counterparts only, and runs the theory check under the literal
          rule.
        type: object
        minProperties: 1
        maxProperties: 3
        propertyNames: {pattern: "^[A-Za-z0-9_]+$"}
        additionalProperties:
          type: object
          minProperties: 1
          maxProperties: 1
          propertyNames: {enum: [gas.eps0, gas.eps_max, gas.lambda_final]}
          additionalProperties:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: [number, "null"]}
