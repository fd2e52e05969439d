# Reduced configuration for CI: same schema and scenes as config/config.yaml, N = 64 disks
# (l_x = l_y = 8), 4 seeds, observation 40 x 64 collisions. Runs end to end in about a minute.

scene_defaults:
  phi: 1.1
  tangential_restitution: 0.5
  lx: 8
  ly: 8
  seeds: 4
  transient: 1280
  collisions: 2560
  observables:
    energy: {stride: 1}
    snapshots: {every: 64}
    traces: {every: 4, disks: 8}

readings:
  tight:
    paper: paper_tight
    control: elastic_tight
    stationary: stationary_tight
    rotating: [rough_tight, rough_tight_beta0]
    rotating_control: rough_elastic_tight
  literal:
    paper: paper_literal
    control: elastic_literal
    stationary: stationary_literal
    rotating: [rough_literal, rough_literal_beta0]
    rotating_control: rough_elastic_literal

scenes:
  paper_tight: {geometry: tight}
  paper_literal: {geometry: literal}
  # The paper's runs after a longer transient (20480 collisions, ~5 relaxation times of eps
  # in the tight box): eps is stationary there. The claims table repeats the claims.
  stationary_tight: {transient: 20480}
  stationary_literal: {transient: 20480}
  elastic_tight:
    observables: {energy: {stride: 64}}
  elastic_literal:
    observables: {energy: {stride: 64}}
  # Rough disks that rotate (docs/model.md): uniform disks, kappa = 1/2, each the paper scene
  # of its reading (a rotating control: the elastic control) with rotation. Roughness absent
  # is beta = -e, the rule whose infinite-inertia limit is the paper's; beta = 0 one more;
  # the control is elastic and perfectly rough (beta = 1: energy conserved).
  rough_tight: {moment_of_inertia: 0.5}
  rough_literal: {moment_of_inertia: 0.5}
  rough_tight_beta0: {moment_of_inertia: 0.5, roughness: 0.0}
  rough_literal_beta0: {moment_of_inertia: 0.5, roughness: 0.0}
  rough_elastic_tight: {moment_of_inertia: 0.5, roughness: 1.0}
  rough_elastic_literal: {moment_of_inertia: 0.5, roughness: 1.0}

analysis:
  spectrum: {sample_every: 10, null_repeats: 5}
  lorentzian: {segment: 64}

figures:
  billiard: {bounces: 30}

# Reduced sweeps (the full ones in config/config.yaml): e x phi at N = 64, and N = 64, 256.
# Lists replace those of config/config.yaml, mappings merge: every axis is given here. One
# job per sweep: the points are small, a job's imports and compilation are not.
sweeps:
  e_phi:
    base: paper_tight
    grid:
      tangential_restitution: [0.5, 1.0]
      phi: [1.1, 2.0]
      geometry: [tight, literal]
      transient: [20]
    per_disk: [transient]
    jobs: 1
  size:
    base: paper_tight
    points: [{lx: 8, ly: 8}, {lx: 16, ly: 16}]
    grid:
      tangential_restitution: [0.5, 1.0]
      geometry: [tight]
    per_disk: [transient, collisions, observables.energy.stride, observables.snapshots.every,
               observables.traces.every]
    jobs: 1
    precision: {kurtosis_normalised: 0.3}
    max_seeds: 12
    equal_cooling: [256]
