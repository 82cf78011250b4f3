# Transition thresholds on a cluster: an overlay on config/config.yaml (docs/transition.md).
#   snakemake transition --profile profiles/slurm \
#     --configfile config/config.yaml config/transition-cluster.yaml
# R = 5000 (the threshold Reynolds number of Reddy et al. 1998's second case), a finer grid
# and a smaller dt; one bisection per (controller, disturbance, resolution) per SLURM job.
transition:
  reynolds: 5000.0
  controllers: [ol, lqr, lqg, min_growth, min_growth_of]
  fine_controllers: [ol, lqr, lqg, min_growth, min_growth_of]
  ranks: 4                   # MPI ranks (cores) per search: the finer grids split 4 ways
  runtime: 2880              # minutes per bisection
  dt: 0.05
  fine_dt: 0.025
  horizon: 2000.0
  control_cutoff: {kx: 2, kz: 2}   # every wave up to the second harmonics, each its own gain
  disturbances:
    vortices:
      grid: {nx: 32, ny: 49, nz: 32}
      fine_grid: {nx: 48, ny: 65, nz: 48}
    oblique:
      grid: {nx: 32, ny: 49, nz: 32}
      fine_grid: {nx: 48, ny: 65, nz: 48}
  criterion:
    laminar_after: 1200.0    # 2.5 x R = 2000's 500 (the breakdowns come later at higher R)
  bracket:
    E_low: 1.0e-7
    E_high: 1.0e-4
