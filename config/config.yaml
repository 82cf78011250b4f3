# The paper: McKernan, Whidborne & Papadakis (2007). Times in h / U_cl.
case:
  alpha: 0.0
  beta: 2.044
  reynolds: 5000.0
outputs: both                # wall shear measured: streamwise (du/dy), spanwise (dw/dy) or both
discretisation: weak         # model (docs/model.md): weak (Galerkin, v(+-1) in the states, Dv = eta = 0
                             # by Nitsche terms: converges spectrally with control) | galerkin (every
                             # BC in the states: LQR converges like N^-2) | collocation | paper-points
shear_stress: true           # measure the stresses (1/R) d/dy, not the rates (docs/lqe_readings.md)
threads: 1                   # BLAS threads per job (multi-threaded OpenBLAS is slower here)
published: data/published.yaml   # the paper's numbers, each with its source

N:
  production: 100            # section 6.6
  open_loop_linear: [10, 20, 30, 40, 50]   # figure 8
  lqr_linear: [30, 50, 100]                # figure 12
  lqe_linear: [30, 50, 70, 100]            # figure 14

energy:
  v_max: 1.0e-4              # E_0: worst open-loop perturbation scaled to max v = 1e-4

lqr:
  r: 128.0                   # section 6.1
  r_sweep: [2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384]
  N_sweep: [10, 20, 30, 50, 100]           # figure 1

lqe:
  s: 0.015625                # 2^-6, section 6.2
  process_noise: tuned-outer # eq. 16 read literally (see docs/lqe_readings.md)
  compare_with: uniform      # figure 13
  s_sweep: [0.0009765625, 0.00390625, 0.015625, 0.0625, 0.25, 1.0, 4.0]   # 2^-10..2^2, 4x apart
  N_sweep: [30, 50, 70, 100]   # theta_Est and slowest pole vs s (section 6.2)

lqg:
  initial_condition: lqr     # X_worst of A - BK (lqr) or of the open loop (open_loop)

linsim:
  dt: 0.5
  t_end: 1000.0              # = cfd.t_end: figures 16-19 show linear and non-linear alike
  t_end_lqr: 4000.0          # LQR runs: the fluid transpired (figure 11) reaches its plateau

modes:
  n_modes: 25

cfd:                         # non-linear finite-volume runs (section 6.7, Table 3)
  # The production grid and dt are the finest members of the convergence studies below,
  # chosen from them: every Table 3 peak within 0.5 % of its extrapolated value.
  grid: {ny: 192, nz: 96, stretching: 2.0}
  dt: 1.0                    # second order in time; the dt error is < 0.1 % of every peak
  t_end: 1000.0              # the paper's figures; LQG 10^4 E_0 is flagged unstable by its onset
  table_window: 600.0        # Table 3: max over t < 600 (<= t_end)
  sample_every: 1            # history every time unit
  checkpoint_every: 200
  blowup_energy: 1.0         # E above this (laminar base flow: 4/15) = unstable
  runs:
    ol: [1, 5625, 10000]
    lqr: [1, 10000]
    lqg: [1, 5625, 10000]
  convergence:               # Table 3's uncertainty: every run to table_window on two more grids of
                             # cfd.grid's family (at cfd.dt) and at two more time steps (on
                             # cfd.grid); the production run is the third member of both
    grids:                   # h = 1/sqrt(ny nz) grows by 1.5 and 2: 192 x 96 -> 128 x 64, 96 x 48
      - {ny: 128, nz: 64, stretching: 2.0}
      - {ny: 96, nz: 48, stretching: 2.0}
    dt: [1.5, 2.0]           # coarser than cfd.dt: cheap; dt = 4 destabilises the LQG loop
    to_t_end: [lqg_m10000]   # these runs' members go on to cfd.t_end: the onset's uncertainty

studies:                     # beyond the paper: `make studies` (not part of `make paper`)
  tolerance: 1.0e-4          # N = smallest candidate whose theta agrees with the next one's
                             # (maps and robustness may set their own `tolerance`, the scaling
                             # an `lqr_tolerance`); with the weak model (docs/model.md) theta_LQR
                             # converges as fast as theta_OL, so 1e-4 holds for both
  N_candidates: [24, 32, 40, 48, 64, 80, 100, 128]
  maps:                      # growth map (theta_OL) and control map (theta_LQR), one grid
    reynolds: 5000.0
    alpha: {start: 0.0, stop: 2.0, num: 32}
    beta: {start: 0.0, stop: 4.0, num: 32}
    r: 128.0                 # LQR weight, one design per (alpha, beta)
  scaling:                   # worst (alpha, beta) against R: grid maximum, then L-BFGS-B
    reynolds: [500, 625, 775, 965, 1200, 1500, 1850, 2300, 2900, 3600, 4500, 5500]
    lqr_supercritical: [6000, 8000, 10000, 15000, 20000]   # LQR only (open loop unstable)
    alpha: {start: 0.0, stop: 2.0, num: 17}   # 0.125 apart: the LQR optimum sits at alpha ~ 0.15-0.3
    beta: {start: 0.0, stop: 4.0, num: 9}
    r: 128.0
  response:                  # forcing response (docs/response.md): H-infinity and H2 maps on
                             # the maps' grid, the worst H-infinity on the scaling's grid and R
    tolerance: 1.0e-6        # N: H-infinity converges spectrally (H2 only like 1/N)
    frequency: {omega_min: 1.0e-5, omega_max: 10.0, num: 121}   # |omega| of sigma_max(omega)
  robustness:                # the paper's LQR and LQG (case, lqr.r, lqe.*) at other R
    tolerance: 1.0e-3        # theta_LQG converges ~1/N (the estimator's noise is defined per
                             # collocation point): changes 4.9e-3 ... 1.4e-4 from N = 24 to 128
    design_reynolds: 5000.0
    reynolds: {start: 1000.0, stop: 10000.0, num: 19}
    sensors: plant           # plant: the plant's own wall shear stress; design: design's C
    dt: 0.5                  # sampling of the LQG zero-estimate worst case
    t_end: 1000.0
  min_growth:                # feedback designed for theta (docs/min_growth.md)
    order: 10                # reduced design model; every gain is evaluated on the full model
    starts: [lq, lmi]        # refine from the LQ gain and from the reduced LMI gain
    rounds: 16               # trust-region rounds of each refinement
    decay_floor: 0.5         # a refinement keeps half its start gain's decay rate -max Re(lambda)
    N: 40                    # trade-off and convergence: theta_LQR converged to 1e-8 by N = 40
    r: [2, 8, 32, 128, 512, 2048, 8192]   # LQR weights of the trade-off (every other of fig. 1)
    mu: [0.1, 0.3, 1.0, 3.0, 10.0]   # LMI input bounds of the trade-off
    orders: [6, 10, 16]      # convergence in the reduced order (at N)
    N_values: [30, 40, 60]   # convergence in N (at order)
    map_N: 32                # unavoidable-rate map over the growth map's grid
    cfd:                     # non-linear runs of the min-growth loops (production grid, dt)
      runs: [1, 5625, 10000]
      t_end: 2100.0          # past t = 2000, a whole number of steps at each dt: 1, 1.5, 2

transition:                  # transition thresholds by 3-D DNS (`make transition`, needs
                             # `make install-dns`; docs/transition.md); not part of `make paper`
  reynolds: 2000.0
  N: 40                      # linear model of the controlled wave (worst state, gains)
  r: 128.0                   # LQR weight (= lqr.r, the paper's); LQG: lqe.s, lqe.process_noise
  controllers: [ol, lqr, lqg]  # on the disturbance's own wave(s): full information or LQG
  ranks: 1                   # MPI ranks per search (mpiexec; 2 ranks: 1.74x one, but 2 searches
                             # at once beat that on 2 cores: docs/dns.md)
  runtime: 240               # minutes per bisection (Snakemake resource)
  dt: 0.1                    # laminar E(t) agrees with dt = 0.05 to 5 digits (docs/transition.md)
  fine_dt: 0.05              # the fine search: finer grid and half the time step ...
  fine_controllers: [ol, lqr]  # ... for these (the cluster overlay: all)
  horizon: 800.0             # past laminar_after: a late breakdown is still seen
  sample_every: 10           # steps between criterion checks
  disturbances:
    vortices:                # alpha = 0 worst state at beta, plus 1 % seeded 3-D noise
      beta: 2.044
      Lx: 6.283185307179586
      grid: {nx: 16, ny: 33, nz: 16}
      fine_grid: {nx: 20, ny: 33, nz: 20}   # the same search again: resolution uncertainty
      noise_fraction: 0.01
      seed: 0
    oblique:                 # worst state at (alpha, beta) and its mirror (alpha, -beta)
      alpha: 1.0
      beta: 1.0
      grid: {nx: 16, ny: 33, nz: 16}
      fine_grid: {nx: 20, ny: 33, nz: 20}
  criterion:                 # cfd/dns/thresholds.Criterion, levels from probe runs (docs)
    turbulent_energy: 5.0e-3   # E held at or above this ...
    shear_ratio: 1.7           # ... with the mean wall shear >= 1.7 x laminar (a laminar
                               # streak 1.26 x, a streak before breakdown 1.5 x, turbulence
                               # 2-3 x on this grid) ...
    turbulent_time: 50.0       # ... this long = turbulent
    laminar_fraction: 0.1      # final E below 0.1 E0 ...
    decay_fraction: 0.5        # ... or below half its peak = laminar ...
    laminar_after: 500.0       # ... but not before t = 500: at 200 (the first searches) an
                               # OL vortex run called laminar broke down at t ~ 290 when run on
                               # (docs/transition.md); else undecided
  bracket:                   # log-space bisection on E0
    E_low: 1.0e-6
    E_high: 1.0e-3
    rel_width: 0.1           # E_turbulent / E_laminar <= 1.1
    expand: 4.0
    max_expansions: 3
    max_runs: 30
    controlled_margin: 1.0   # a controlled search starts from the open loop's bracket widened
                             # 2x each way (then by `expand` if its threshold moved more)
