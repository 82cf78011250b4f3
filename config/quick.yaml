# Small N and short times: the whole DAG in the test suite.
case:
  alpha: 0.0
  beta: 2.044
  reynolds: 5000.0
outputs: both                # wall shear measured: streamwise (du/dy), spanwise (dw/dy) or both
discretisation: weak         # model (docs/model.md): weak (Galerkin, v(+-1) in the states, Dv = eta = 0
                             # by Nitsche terms: converges spectrally with control) | galerkin (every
                             # BC in the states: LQR converges like N^-2) | collocation | paper-points
shear_stress: true           # measure the stresses (1/R) d/dy, not the rates (docs/lqe_readings.md)
threads: 1
published: data/published.yaml   # the paper's numbers, each with its source

N:
  production: 24
  open_loop_linear: [12, 24]
  lqr_linear: [16, 24]
  lqe_linear: [16, 24]

energy:
  v_max: 1.0e-4

lqr:
  r: 128.0
  r_sweep: [8, 128, 2048]
  N_sweep: [12, 24]

lqe:
  s: 0.015625
  process_noise: tuned-outer
  compare_with: uniform      # figure 13
  s_sweep: [0.00390625, 0.015625, 0.0625]
  N_sweep: [16, 24]

lqg:
  initial_condition: lqr

linsim:
  dt: 0.5
  t_end: 600.0
  t_end_lqr: 4000.0          # figure 11 reaches its plateau (cheap at small N)

modes:
  n_modes: 10

cfd:
  grid: {ny: 24, nz: 12, stretching: 2.0}
  dt: 0.5                    # the production dt: few steps, so the studies below stay cheap
  t_end: 300.0
  table_window: 150.0        # the studies run to here; must not exceed t_end
  sample_every: 2
  checkpoint_every: 100
  blowup_energy: 1.0
  runs:
    ol: [1, 5625, 10000]
    lqr: [1, 10000]
    lqg: [1, 5625, 10000]
  convergence:               # tiny: the test suite runs these for all 8 runs
    grids:                   # one coarser and one finer (the paper's config: both coarser)
      - {ny: 24, nz: 8, stretching: 2.0}   # ny < 24 blows the LQG 1e4 E0 run up
      - {ny: 32, nz: 12, stretching: 2.0}
    dt: [0.25, 1.0]          # one finer, one coarser
    to_t_end: [lqg_m10000]

studies:
  tolerance: 1.0e-2            # coarse, like everything here
  N_candidates: [16, 20, 24, 32]
  maps:
    reynolds: 2000.0
    alpha: {start: 0.0, stop: 2.0, num: 3}
    beta: {start: 0.0, stop: 4.0, num: 3}
    r: 128.0
  scaling:
    reynolds: [500, 1000, 2000]
    lqr_supercritical: [8000]
    alpha: {start: 0.0, stop: 2.0, num: 2}
    beta: {start: 0.0, stop: 4.0, num: 3}
    r: 128.0
    lqr_tolerance: 1.0e-2    # (set here: config.yaml's value would apply otherwise)
  response:
    tolerance: 2.0e-2          # H-infinity at the probes changes 1.5e-2 from N = 24 to 32
    frequency: {omega_min: 1.0e-4, omega_max: 10.0, num: 21}
  robustness:
    tolerance: 1.0e-2
    design_reynolds: 5000.0
    reynolds: {start: 2000.0, stop: 8000.0, num: 3}
    sensors: plant
    dt: 1.0
    t_end: 600.0
  min_growth:
    order: 4
    starts: [lq]
    rounds: 1
    decay_floor: 0.5
    N: 12
    r: [8, 128]
    mu: [1.0]
    orders: [3, 4]
    N_values: [10, 12]
    map_N: 12
    cfd:
      runs: [10000]
      t_end: 300.0

transition:                  # one tiny bisection step per job: wiring, not thresholds
  reynolds: 2000.0
  N: 16
  r: 128.0
  controllers: [ol, lqr, lqg, min_growth_of]
  fine_controllers: [ol, lqr, lqg, min_growth_of]   # every fine search's wiring
  ranks: 1
  runtime: 10
  dt: 0.05
  fine_dt: 0.05
  horizon: 1.0
  sample_every: 5
  disturbances:
    vortices:
      beta: 2.044
      Lx: 6.283185307179586
      grid: {nx: 4, ny: 24, nz: 8}
      fine_grid: {nx: 4, ny: 32, nz: 8}   # (set here: config.yaml's would apply otherwise)
      noise_fraction: 0.01
      seed: 0
    oblique:
      alpha: 1.0
      beta: 1.0
      grid: {nx: 8, ny: 24, nz: 8}
      fine_grid: {nx: 8, ny: 32, nz: 8}   # (set here: config.yaml's would apply otherwise)
  criterion:
    turbulent_energy: 1.0e-2
    shear_ratio: 1.3
    turbulent_time: 50.0
    laminar_fraction: 0.1
    decay_fraction: 0.1
  bracket:
    E_low: 1.0e-7
    E_high: 1.0e-4
    rel_width: 0.1
    max_runs: 1              # one run: t <= 1 decides nothing, the search stops 'undecided'
    controlled_margin: 1.0   # the wiring (no OL bracket here: the controlled start E_low)
