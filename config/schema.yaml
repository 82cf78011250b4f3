$schema: "https://json-schema.org/draft/2020-12/schema"
title: poiseuille-control workflow configuration
type: object
additionalProperties: false
definitions:
  N:
    type: integer
    minimum: 8
    maximum: 400   # the command line's ceiling (cli.N_MAX): the cost grows as N^3
  N_list:
    type: array
    items: {$ref: "#/definitions/N"}
    minItems: 1
    uniqueItems: true
  positive:
    type: number
    exclusiveMinimum: 0
  multiples:
    type: array
    items: {type: integer, minimum: 1}
    uniqueItems: true
  axis:
    type: object
    additionalProperties: false
    required: [start, stop, num]
    properties:
      start: {type: number, minimum: 0}
      stop: {type: number, minimum: 0}
      num: {type: integer, minimum: 1}
  reynolds_list:
    type: array
    items: {$ref: "#/definitions/positive"}
    uniqueItems: true
  dns_grid:                  # the 3-D DNS box's Fourier (even) and Chebyshev sizes
    type: object
    additionalProperties: false
    required: [nx, ny, nz]
    properties:
      nx: {type: integer, minimum: 2, multipleOf: 2}
      ny: {type: integer, minimum: 8}
      nz: {type: integer, minimum: 2, multipleOf: 2}
  grid:
    type: object
    additionalProperties: false
    required: [ny, nz, stretching]
    properties:
      ny: {type: integer, minimum: 8}
      nz: {type: integer, minimum: 4}
      # tanh clustering (cfd/grid.py); from about 20 the wall cells are zero wide in floats
      stretching: {type: number, minimum: 0, maximum: 10}
required: [case, outputs, discretisation, shear_stress, threads, published, N, energy, lqr, lqe, lqg,
           linsim, modes, cfd, studies]
properties:
  case:
    type: object
    additionalProperties: false
    required: [alpha, beta, reynolds]
    properties:
      alpha: {type: number}
      beta: {type: number}
      reynolds: {$ref: "#/definitions/positive"}
  outputs:
    enum: [streamwise, spanwise, both]
  discretisation:
    enum: [weak, galerkin, collocation, paper-points]
  shear_stress:
    type: boolean
  threads:
    type: integer
    minimum: 1
  published:
    type: string
  N:
    type: object
    additionalProperties: false
    required: [production, open_loop_linear, lqr_linear, lqe_linear]
    properties:
      production: {$ref: "#/definitions/N"}
      open_loop_linear: {$ref: "#/definitions/N_list"}
      lqr_linear: {$ref: "#/definitions/N_list"}
      lqe_linear: {$ref: "#/definitions/N_list"}
  energy:
    type: object
    additionalProperties: false
    required: [v_max]
    properties:
      v_max: {$ref: "#/definitions/positive"}
  lqr:
    type: object
    additionalProperties: false
    required: [r, r_sweep, N_sweep]
    properties:
      r: {$ref: "#/definitions/positive"}
      r_sweep:
        type: array
        items: {$ref: "#/definitions/positive"}
        minItems: 1
        uniqueItems: true
      N_sweep: {$ref: "#/definitions/N_list"}
  lqe:
    type: object
    additionalProperties: false
    required: [s, process_noise, compare_with, s_sweep, N_sweep]
    properties:
      s: {$ref: "#/definitions/positive"}
      s_sweep:
        type: array
        items: {$ref: "#/definitions/positive"}
        minItems: 1
        uniqueItems: true
      N_sweep: {$ref: "#/definitions/N_list"}
      theta_est: {enum: [E_est, E_error]}
      process_noise: {enum: [tuned, tuned-outer, uniform]}
      compare_with: {enum: [tuned, tuned-outer, uniform]}
  lqg:
    type: object
    additionalProperties: false
    required: [initial_condition]
    properties:
      initial_condition: {enum: [lqr, open_loop]}
  linsim:
    type: object
    additionalProperties: false
    required: [dt, t_end, t_end_lqr]
    properties:
      dt: {$ref: "#/definitions/positive"}
      t_end: {$ref: "#/definitions/positive"}
      t_end_lqr: {$ref: "#/definitions/positive"}   # the LQR runs: figure 11's plateau
  modes:
    type: object
    additionalProperties: false
    required: [n_modes]
    properties:
      n_modes: {type: integer, minimum: 2}
  cfd:
    type: object
    additionalProperties: false
    required: [grid, dt, t_end, table_window, sample_every, checkpoint_every, blowup_energy,
               runs, convergence]
    properties:
      grid: {$ref: "#/definitions/grid"}
      dt: {$ref: "#/definitions/positive"}
      t_end: {$ref: "#/definitions/positive"}
      table_window: {$ref: "#/definitions/positive"}
      sample_every: {type: integer, minimum: 1}
      checkpoint_every: {type: integer, minimum: 1}
      blowup_energy: {$ref: "#/definitions/positive"}
      runs:
        type: object
        additionalProperties: false
        properties:
          ol: {$ref: "#/definitions/multiples"}
          lqr: {$ref: "#/definitions/multiples"}
          lqg: {$ref: "#/definitions/multiples"}
      convergence:
        type: object
        additionalProperties: false
        required: [grids, dt]
        properties:
          grids:
            type: array
            items: {$ref: "#/definitions/grid"}
            minItems: 2
            maxItems: 2
          dt:
            type: array
            items: {$ref: "#/definitions/positive"}
            minItems: 2
            maxItems: 2
            uniqueItems: true
          to_t_end:
            type: array
            items: {type: string, pattern: "^(ol|lqr|lqg)_m[0-9]+$"}
            uniqueItems: true
  studies:
    type: object
    additionalProperties: false
    required: [tolerance, N_candidates, maps, scaling, response, robustness, min_growth]
    properties:
      tolerance: {$ref: "#/definitions/positive"}
      N_candidates:
        allOf:
          - {$ref: "#/definitions/N_list"}
          - {minItems: 2}
      maps:
        type: object
        additionalProperties: false
        required: [reynolds, alpha, beta, r]
        properties:
          tolerance: {$ref: "#/definitions/positive"}
          reynolds: {$ref: "#/definitions/positive"}
          alpha: {$ref: "#/definitions/axis"}
          beta: {$ref: "#/definitions/axis"}
          r: {$ref: "#/definitions/positive"}
      scaling:
        type: object
        additionalProperties: false
        required: [reynolds, lqr_supercritical, alpha, beta, r]
        properties:
          lqr_tolerance: {$ref: "#/definitions/positive"}
          reynolds:
            allOf:
              - {$ref: "#/definitions/reynolds_list"}
              - {minItems: 2}
          lqr_supercritical: {$ref: "#/definitions/reynolds_list"}
          alpha: {$ref: "#/definitions/axis"}
          beta: {$ref: "#/definitions/axis"}
          r: {$ref: "#/definitions/positive"}
      response:
        type: object
        additionalProperties: false
        required: [tolerance, frequency]
        properties:
          tolerance: {$ref: "#/definitions/positive"}
          frequency:
            type: object
            additionalProperties: false
            required: [omega_min, omega_max, num]
            properties:
              omega_min: {$ref: "#/definitions/positive"}
              omega_max: {$ref: "#/definitions/positive"}
              num: {type: integer, minimum: 2}
      robustness:
        type: object
        additionalProperties: false
        required: [design_reynolds, reynolds, sensors, dt, t_end]
        properties:
          tolerance: {$ref: "#/definitions/positive"}
          design_reynolds: {$ref: "#/definitions/positive"}
          reynolds:
            allOf:
              - {$ref: "#/definitions/axis"}
              - {properties: {start: {exclusiveMinimum: 0}}}
          sensors: {enum: [plant, design]}
          dt: {$ref: "#/definitions/positive"}
          t_end: {$ref: "#/definitions/positive"}
      min_growth:
        type: object
        additionalProperties: false
        required: [order, starts, rounds, decay_floor, N, r, mu, orders, N_values, map_N, cfd]
        properties:
          order: {type: integer, minimum: 2}
          starts:
            type: array
            items: {enum: [lq, lmi]}
            minItems: 1
            uniqueItems: true
          rounds: {type: integer, minimum: 1}
          decay_floor: {type: number, minimum: 0, exclusiveMaximum: 1}
          N: {$ref: "#/definitions/N"}
          r:
            type: array
            items: {$ref: "#/definitions/positive"}
            minItems: 2
            uniqueItems: true
          mu:
            type: array
            items: {$ref: "#/definitions/positive"}
            minItems: 1
            uniqueItems: true
          orders:
            type: array
            items: {type: integer, minimum: 2}
            minItems: 2
            uniqueItems: true
          N_values:
            allOf:
              - {$ref: "#/definitions/N_list"}
              - {minItems: 2}
          map_N: {$ref: "#/definitions/N"}
          cfd:
            type: object
            additionalProperties: false
            required: [runs, t_end]
            properties:
              runs:
                allOf:
                  - {$ref: "#/definitions/multiples"}
                  - {minItems: 1}
              t_end: {$ref: "#/definitions/positive"}
  transition:                # optional: `make transition` (DNS); the rules exist only with it
    type: object
    additionalProperties: false
    required: [reynolds, N, r, controllers, ranks, runtime, dt, horizon, sample_every,
               disturbances, criterion, bracket]
    properties:
      reynolds: {$ref: "#/definitions/positive"}
      N: {$ref: "#/definitions/N"}
      r: {$ref: "#/definitions/positive"}
      controllers:
        type: array
        items: {enum: [ol, lqr, lqg, min_growth, min_growth_of]}
        minItems: 1
        uniqueItems: true
      ranks: {type: integer, minimum: 1}
      runtime: {type: integer, minimum: 1}
      dt: {$ref: "#/definitions/positive"}
      fine_dt: {$ref: "#/definitions/positive"}   # the fine search's dt (default: dt)
      control_cutoff:        # control every wave up to these indices (default: the disturbance's)
        type: object
        additionalProperties: false
        required: [kx, kz]
        properties:
          kx: {type: integer, minimum: 0}
          kz: {type: integer, minimum: 0}
      fine_controllers:      # the controllers with a fine search (default: every controller)
        type: array
        items: {enum: [ol, lqr, lqg, min_growth, min_growth_of]}
        uniqueItems: true
      horizon: {$ref: "#/definitions/positive"}
      sample_every: {type: integer, minimum: 1}
      disturbances:
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          vortices:
            type: object
            additionalProperties: false
            required: [beta, Lx, grid]
            properties:
              beta: {$ref: "#/definitions/positive"}
              Lx: {$ref: "#/definitions/positive"}
              grid: {$ref: "#/definitions/dns_grid"}
              fine_grid: {$ref: "#/definitions/dns_grid"}
              noise_fraction: {type: number, minimum: 0, exclusiveMaximum: 1}
              seed: {type: integer, minimum: 0}
          oblique:
            type: object
            additionalProperties: false
            required: [alpha, beta, grid]
            properties:
              alpha: {$ref: "#/definitions/positive"}
              beta: {$ref: "#/definitions/positive"}
              grid: {$ref: "#/definitions/dns_grid"}
              fine_grid: {$ref: "#/definitions/dns_grid"}
      criterion:
        type: object
        additionalProperties: false
        required: [turbulent_energy, turbulent_time, laminar_fraction, decay_fraction]
        properties:
          turbulent_energy: {$ref: "#/definitions/positive"}
          turbulent_time: {type: number, minimum: 0}
          shear_ratio: {$ref: "#/definitions/positive"}
          laminar_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          decay_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
          laminar_after: {type: number, minimum: 0}
      bracket:
        type: object
        additionalProperties: false
        required: [E_low, E_high, rel_width]
        properties:
          E_low: {$ref: "#/definitions/positive"}
          E_high: {$ref: "#/definitions/positive"}
          rel_width: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          expand: {type: number, exclusiveMinimum: 1}
          max_expansions: {type: integer, minimum: 0}
          max_runs: {type: integer, minimum: 1}
          controlled_margin: {type: number, exclusiveMinimum: 0}
