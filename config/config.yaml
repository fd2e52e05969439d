# The paper's parameters (Taguchi & Takayasu 1995): N = 256 disks (l_x = l_y = 16), phi = 1.1,
# tangential restitution e = 0.5, normal restitution r = 1, observation 40 x 256 collisions.
# Every key is documented in config/README.md; defaults live in workflow/schemas/config.schema.yaml.


# Keys every scene shares unless it sets its own: the paper's run.
scene_defaults:
  phi: 1.1
  tangential_restitution: 0.5
  normal_restitution: 1.0
  lx: 16
  ly: 16
  seeds: 10
  transient: 5120
  collisions: 10240
  observables:
    energy: {stride: 1}
    snapshots: {every: 256}
    traces: {every: 8, disks: 16}

# The paper's box height has two readings (docs/model.md): both are run and shown. A reading's
# control is its paper scene with e = r = 1; its stationary and rotating scenes are its paper
# scene, its rotating control is its control; each changed only where it says so below: edit
# a paper scene and all follow it.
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
  # The paper's runs after a longer transient (81920 collisions, ~5 relaxation times of eps
  # in the tight box): eps is stationary there. The claims table repeats the claims.
  stationary_tight: {transient: 81920}
  stationary_literal: {transient: 81920}
  # Elastic controls (e = 1): the paper's Gaussian PDF and the Lorentzian comparison. E is
  # conserved, so an energy sample every N collisions is enough.
  elastic_tight:
    observables: {energy: {stride: 256}}
  elastic_literal:
    observables: {energy: {stride: 256}}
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
  dissipation: {windows: 8}
  spectrum: {sample_every: 10, window: hann, fit_bins: 12, null_repeats: 20}
  pdf: {bins: 41, range: 6.0}
  displacement: {lag_snapshots: 20, grid: 6, shuffles: 40}
  lorentzian: {segment: 256}

figures:
  box: {lx: 6, ly: 6, phi_dense: 1.0, phi_expanded: 1.3}
  billiard: {phi: 1.1, bounces: 60, seed: 1}

claims:
  sigmas: 2.0
  eps_drift_max: 0.2
  slope_tolerance: 0.3
  tau_tolerance: 0.2
  slow_weight_max: 0.1

# Beyond the paper (`snakemake --cores 2 sweeps`, not in the default target; config/README.md):
# where do its claims hold? Points equal to a scene above reuse its runs. e = 1 is each
# point's elastic control (the PDF, eddy and Lorentzian claims compare against it).
sweeps:
  # e x phi (near-jammed to dilute) x both readings x the paper's and the stationary
  # transient (20 and 320 collisions per disk), N = 256, 10 seeds.
  e_phi:
    base: paper_tight
    grid:
      tangential_restitution: [0.0, 0.25, 0.5, 0.75, 0.9, 1.0]
      phi: [1.02, 1.05, 1.1, 1.3, 2.0, 3.0]
      geometry: [tight, literal]
      transient: [20, 320]
    per_disk: [transient]
    jobs: 6
  # N = 256 ... 16384 at phi = 1.1, e = 0.5 and its control, both readings, the paper's
  # protocol in collisions per disk (transient 20, observation 40, snapshots every N), and
  # at N = 1024 and 4096 each inelastic point again over the same energy decay as N = 256
  # (equal_cooling: runs up to 100x longer, with the first round's 10 seeds; N = 16384 on a
  # cluster, docs/cluster.md). The scene's 10 seeds are a first round: each point then
  # runs the seeds its kurtosis needs for a standard error of 0.1, at most max_seeds.
  size:
    base: paper_tight
    points: [{lx: 16, ly: 16}, {lx: 32, ly: 32}, {lx: 64, ly: 64}, {lx: 128, ly: 128}]
    grid:
      tangential_restitution: [0.5, 1.0]
      geometry: [tight, literal]
    per_disk: [transient, collisions, observables.energy.stride, observables.snapshots.every,
               observables.traces.every]
    jobs: 4
    precision: {kurtosis_normalised: 0.1}
    max_seeds: 250
    equal_cooling: [1024, 4096]
