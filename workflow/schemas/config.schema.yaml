$schema: "https://json-schema.org/draft/2020-12/schema"
title: Configuration of the Taguchi & Takayasu (1995) reproduction
description: >
  Every key is documented in config/README.md. Defaults below are filled in by
  snakemake.utils.validate, so a config file only needs to state what differs.
type: object
additionalProperties: false
required: [scenes, readings]

properties:
  readings:
    type: object
    description: >
      The two readings of the paper's box height (tight, literal), each naming the
      scene of the paper's run and its elastic (e = 1) control. The control and the
      stationary scene are their paper scene changed only where they say so (the control
      with e = r = 1 by default): an edited paper scene carries them with it.
    minProperties: 1
    propertyNames: {enum: [tight, literal]}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [paper, control]
      properties:
        paper: {type: string, description: "scene of the paper's run (the paper has e = 0.5)"}
        control: {type: string, description: "the paper scene with e = r = 1"}
        stationary:
          type: string
          description: >
            optional: the paper's run after a longer transient (eps stationary); the
            claims table repeats the paper's claims for it
        rotating:
          type: array
          items: {type: string}
          description: >
            optional: scenes of rough disks that rotate (moment_of_inertia > 0); the
            claims table repeats the paper's claims for each, against rotating_control
        rotating_control:
          type: string
          description: >
            the elastic control of the rotating scenes: rough disks with
            normal_restitution 1 and roughness -1 or +1 (energy conserved)

  scene_defaults:
    $ref: "#/$defs/scene"
    description: >
      keys every scene shares unless it sets its own (a control or stationary scene takes
      them from its reading's paper scene first; src/edmd/pipeline/scenes.py)

  scenes:
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/scene"}

  sweeps:
    type: object
    default: {}
    description: >
      Parameter sweeps beyond the paper (src/edmd/pipeline/sweep_plan.py, workflow/rules/sweeps.smk),
      run by `snakemake sweeps` only. Each expands into scenes of their own; a point equal
      to a scene above reuses its runs.
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [base]
      properties:
        base: {type: string, description: the scene whose keys the sweep changes}
        grid:
          type: object
          description: >
            scene key (dotted for observables) -> list of values; the sweep runs every
            combination
        points:
          type: array
          description: >
            explicit points (mappings of scene keys to values), each combined with every
            combination of the grid
        per_disk:
          type: array
          default: []
          description: >
            integer scene keys given in collisions per disk (in the axes, and the base's
            value over its N), so that they scale with N
        jobs:
          type: integer
          minimum: 1
          maximum: 1000
          default: 4
          description: >
            jobs the sweep's new points are batched into (near-equal cost); each job
            simulates and analyses its points in one process
        disks_per_cell:
          type: integer
          minimum: 2
          maximum: 1000000
          default: 16
          description: cell size of the clustering measure (mean disks per cell)
        precision:
          type: object
          additionalProperties: {type: number, exclusiveMinimum: 0}
          description: >
            measure of the sweep table -> the standard error it needs; the scene's `seeds`
            are then a first round, and each point runs as many seeds as its first-round
            scatter asks for (up to max_seeds)
        max_seeds:
          type: integer
          minimum: 2
          maximum: 100000
          default: 100
          description: the most seeds a point runs for its precision
        equal_cooling:
          type: array
          items: {type: integer, minimum: 1}
          default: []
          description: >
            numbers of disks N at which a sweep over N also observes each inelastic point
            over the same energy decay as its point at the base's N (probe runs find the
            lengths; the runs take the base scene's seeds)

  analysis:
    type: object
    additionalProperties: false
    default: {}
    properties:
      dissipation:
        type: object
        additionalProperties: false
        default: {}
        properties:
          windows:
            type: integer
            minimum: 1
            maximum: 1000
            default: 8
            description: eps is also measured in this many equal windows of the observation
      spectrum:
        type: object
        additionalProperties: false
        default: {}
        properties:
          sample_every:
            type: integer
            minimum: 1
            maximum: 1000000000
            default: 10
            description: E~ is sampled every this many collisions (paper 10)
          window:
            type: string
            enum: [hann, boxcar]
            default: hann
          fit_bins:
            type: integer
            minimum: 3
            maximum: 1000
            default: 12
            description: log-spaced frequency bins for the slope fit
          null_repeats:
            type: integer
            minimum: 1
            maximum: 10000
            default: 20
            description: shuffles per run for the shuffled-increment null model
          null_windows:
            type: integer
            minimum: 1
            maximum: 1000
            default: 8
            description: >
              windows of the drift-aware null (increments shuffled only within each window,
              so every window keeps its own eps)
          null_seed:
            type: integer
            minimum: 0
            maximum: 4294967295
            default: 19950101
            description: >
              seed of the shuffled-increment nulls: each scene draws them from a generator
              started from it
      pdf:
        type: object
        additionalProperties: false
        default: {}
        properties:
          bins:
            type: integer
            minimum: 5
            maximum: 100000
            default: 41
          range:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 6.0
            description: histogram range in units of the standard deviation of v~_x
      displacement:
        type: object
        additionalProperties: false
        default: {}
        properties:
          lag_snapshots:
            type: integer
            minimum: 1
            maximum: 1000000
            default: 20
            description: dn in snapshot intervals (paper 20 x 256 collisions)
          grid:
            type: integer
            minimum: 2
            maximum: 1000
            default: 6
            description: coarse-graining cells along x for the vorticity map
          shuffles:
            type: integer
            minimum: 1
            maximum: 100000
            default: 40
            description: shuffled fields per displacement field for the eddy null models
          levels:
            type: integer
            minimum: 1
            maximum: 12
            default: 3
            description: >
              scales of the vortex number: level 0 the whole box, level k ~ 2^k sub-boxes
              along the shorter side
          null_seed:
            type: integer
            minimum: 0
            maximum: 4294967295
            default: 19950102
            description: >
              seed of the shuffled displacement fields: each scene draws them from a
              generator started from it
      lorentzian:
        type: object
        additionalProperties: false
        default: {}
        properties:
          segment:
            type: integer
            minimum: 8
            maximum: 1048576
            default: 256
            description: samples per periodogram segment of a single disk's v~_x

  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      box:
        type: object
        additionalProperties: false
        default: {}
        description: >
          the drawn lattice of Fig. 1; at most 100 x 100 disks (a figure of 10^10 disks
          took 24 GB to draw)
        properties:
          lx: {type: integer, minimum: 1, maximum: 100, default: 6}
          ly: {type: integer, minimum: 2, maximum: 100, default: 6}
          phi_dense: {type: number, minimum: 1.0, maximum: 100, default: 1.0}
          phi_expanded: {type: number, minimum: 1.0, maximum: 100, default: 1.3}
      billiard:
        type: object
        additionalProperties: false
        default: {}
        properties:
          phi: {type: number, exclusiveMinimum: 1.0, maximum: 100, default: 1.1}
          bounces: {type: integer, minimum: 1, maximum: 100000, default: 60}
          seed: {type: integer, minimum: 0, maximum: 9223372036854775807, default: 1}

  movies:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The movies target (snakemake movies): one movie of one seed for the paper scene and
      the control of each reading, and its first rotating scene, from movie scenes that
      record a snapshot every `every_per_disk` collisions per disk.
    properties:
      every_per_disk:
        type: integer
        minimum: 1
        maximum: 1000
        default: 1
        description: collisions per disk between two frames
      fps:
        type: integer
        minimum: 1
        maximum: 120
        default: 20
        description: frames per second of the movies
      dpi:
        type: integer
        minimum: 20
        maximum: 600
        default: 100
        description: resolution of the movies' frames

  limits:
    type: object
    additionalProperties: false
    default: {}
    description: Bounds every scene is checked against before any job.
    properties:
      cpu_hours_per_run:
        type: number
        exclusiveMinimum: 0
        maximum: 1000000
        default: 24
        description: >
          estimated CPU hours of one run (one seed) at most; the estimate takes the
          engine's slowest measured rate (edmd.pipeline.config.SLOWEST_RATE)

  claims:
    type: object
    additionalProperties: false
    default: {}
    description: thresholds that turn the measured numbers into verdicts
    properties:
      sigmas:
        type: number
        exclusiveMinimum: 0
        default: 2.0
        description: a difference counts when it exceeds this many standard errors
      eps_drift_max:
        type: number
        exclusiveMinimum: 0
        default: 0.2
        description: largest relative spread of the windowed eps for "a constant rate"
      slope_tolerance:
        type: number
        exclusiveMinimum: 0
        default: 0.3
        description: "|alpha + 2| allowed for 'close to -2' (on top of the error bar)"
      slow_weight_max:
        type: number
        minimum: 0
        maximum: 1
        default: 0.1
        description: >
          largest weight of a slow exponential in a single disk's velocity autocorrelation
          still called "Lorentzian" (one time scale)
      tau_tolerance:
        type: number
        exclusiveMinimum: 0
        default: 0.2
        description: relative difference of relaxation times still called indistinguishable
      gaussian_margin:
        type: number
        minimum: 0
        default: 0.1
        description: >
          excess kurtosis of the elastic control still called Gaussian beyond its error bar:
          |kurtosis| <= sigmas errors + this
      kurtosis_resolution:
        type: number
        exclusiveMinimum: 0
        default: 0.5
        description: >
          the PDF claim, when not reproduced, is inconclusive if the inelastic run's kurtosis
          error bar (sigmas errors) is wider than this, else not reproduced
      lorentzian_max_residual:
        type: number
        exclusiveMinimum: 0
        default: 0.35
        description: >
          largest rms log residual of a single-disk spectrum's Lorentzian fit still called a
          Lorentzian (larger, for either run: not reproduced)

$defs:
  scene:
    type: object
    additionalProperties: false
    properties:
      geometry:
        type: string
        enum: [tight, literal]
        default: tight
        description: reading of the paper's box height (docs/model.md)
      boundary: {type: string, enum: [walls, periodic], default: walls}
      phi:
        type: number
        minimum: 1.0
        maximum: 100
        default: 1.1
        description: expansion rate (at most 100; ~phi^2 cell crossings per collision)
      tangential_restitution: {type: number, minimum: 0, maximum: 1, default: 0.5}
      normal_restitution: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0}
      moment_of_inertia:
        type: number
        minimum: 0
        maximum: 1.0e+15
        default: 0
        description: >
          kappa = I / (m a^2) of rough disks that rotate (uniform disk 0.5); 0 = the
          paper's disks, which do not rotate (docs/model.md)
      roughness:
        type: number
        minimum: -1
        maximum: 1
        description: >
          beta of rough disks (-1 smooth, +1 perfectly rough), replaces
          tangential_restitution; absent: -e (the rule whose infinite-inertia limit is the
          paper's). Needs moment_of_inertia > 0
      lx: {type: integer, minimum: 1, maximum: 10000, default: 16}
      ly: {type: integer, minimum: 2, maximum: 10000, default: 16}
      seeds:
        type: integer
        minimum: 1
        maximum: 1000000
        default: 10
        description: number of runs (one simulate job each; their total is bounded too)
      first_seed: {type: integer, minimum: 0, maximum: 4611686018427387904, default: 1}
      transient:
        type: integer
        minimum: 0
        maximum: 1000000000000
        default: 5120
        description: collisions simulated and discarded before the observation
      collisions:
        type: integer
        minimum: 1
        maximum: 1000000000000
        default: 10240
        description: collisions observed after the transient (paper 40 x 256)
      count_walls:
        type: boolean
        default: false
        description: n_col counts wall hits too
      observables:
        type: object
        additionalProperties: false
        default: {}
        properties:
          energy:
            type: object
            additionalProperties: false
            properties:
              stride: {type: integer, minimum: 1, default: 1}
          snapshots:
            type: object
            additionalProperties: false
            properties:
              every: {type: integer, minimum: 1, default: 256}
          traces:
            type: object
            additionalProperties: false
            properties:
              every: {type: integer, minimum: 1, default: 8}
              disks:
                type: integer
                minimum: 1
                default: 16
                description: number of traced disks, spread evenly over the indices
