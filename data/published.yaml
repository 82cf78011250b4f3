# Numbers published in McKernan, Whidborne & Papadakis (2007), "Linear quadratic control of
# plane Poiseuille flow - the transient behaviour", Int. J. Control 80(12).
# Transcribed by hand from the paper; the comment beside each value names where it is printed
# (section, table, figure or the nomenclature list). Read by the workflow (config key
# `published`), the tests (tests/conftest.py) and research/lqe_readings.py; nothing copies
# these numbers into an output. Times in units of h / U_cl.
case:                                   # the test case, section 3 ("alpha = 0, beta = 2.044, R = 5000")
  alpha: 0.0                            # section 3
  beta: 2.044                           # section 3
  reynolds: 5000.0                      # section 3
  N: 100                                # section 6 ("N = 100 is used ... except where
                                        # convergence is investigated"), section 6.6
weights:
  r: 128.0                              # section 6.1: R = r^2 I, "r = 128 was selected"
  s: 0.015625                           # section 6.2: V = s I, "s = 2^-6 ~ 0.0156 is selected"
sweeps:
  r: [2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384]  # section 6.1, fig. 1: r = 2^1 .. 2^14
  N_open_loop_linear: [10, 20, 30, 40, 50]                                 # section 6.4, fig. 8
  N_converged:
    lqr_synthesis: 30                   # section 6.1 ("has occurred by N = 30"), section 6.6
    lqe_synthesis: 70                   # section 6.2 ("does not occur until N = 70"), section 6.6
    lqr_linear_sim: 30                  # section 6.4 (fig. 12, "even the lowest N = 30"), section 6.6
    lqe_linear_sim: 50                  # section 6.4 (fig. 14, "not fully converged below N = 50"), section 6.6
riccati_relative_residual_max:          # ||ric(P)||_F / ||P||_F
  lqr: 1.0e-9                           # section 6.1 ("less than 10^-9")
  lqe: 1.0e-7                           # section 6.2 ("less than 10^-7 for the tuned estimator")
table1:                                 # Table 1: diachronic transient energy bound theta
  eigensystem:                          # Table 1, "Eigensystem Calculation (26)"
    ol: 4896.94                         # Table 1; also section 6.3 (fig. 2 golden section search)
    ol_time: 379.16                     # Table 1; also section 6.3
    lqr: 848.81                         # Table 1; also section 6.4 ("848.81 from figure 1")
    lqr_time: 187.03                    # Table 1
  linear_simulation:                    # Table 1, "Linear Simulation"
    ol: 4896.94                         # Table 1; also section 6.4 (fig. 8)
    ol_time: 379.5                      # Table 1; also section 6.4 ("at time 379.5")
    lqr: 848.80                         # Table 1; also section 6.4 (fig. 12)
    lqr_time: 187.5                     # Table 1
table2:                                 # Table 2: by linear simulation from worst initial
                                        # conditions, zero initial estimates (section 6.5)
  ol_theta: 4896.94                     # Table 2, "OL theta"
  lqr_theta: 848.80                     # Table 2, "LQR theta"
  ol_lqe_theta_est: 4235.73             # Table 2, "OL LQE theta_Est"
  lqg_theta: 937.00                     # Table 2, "LQG theta"; the text of section 6.4
                                        # (fig. 15) says "approximately 934.00"
  lqg_lqe_theta_est: 729.30             # Table 2, "LQE theta_Est in LQG"
external:
  butler_farrell_1992:                  # section 6.3, quoting Butler & Farrell (1992, p1647)
    theta: 4897                         # section 6.3
    time: 379                           # section 6.3
text:
  E0: 2.26e-9                           # section 6.7 and nomenclature: energy of the worst OL
                                        # perturbation scaled to max v = 1e-4
  base_flow_energy_density: 0.0667      # section 6.4 (fig. 10 discussion): "1/15 ~ 0.0667"
  lqr_upper_wall_velocity_peak: 1.75    # section 6.4, fig. 10, unit initial energy
  lqr_fluid_transpired_peak: 515        # section 6.4, fig. 11, channel half-heights, unit initial energy
  pair_bound_max_ol: 2.5e5              # section 6.3, fig. 6, pair (4,5)
  pair_bound_max_lqr: 3.0e3             # section 6.3, fig. 7, pairs (1,5) and (1,4)
  small_perturbation_energy_agreement: 0.003  # section 6.7 ("to within 0.3%"): states vs mesh
                                              # integration, LQR, small perturbation
  large_perturbation_lqr_state_energy_underestimate: 0.44  # section 6.7 ("under estimates ... by 44%")
table3:                      # Table 3: non-linear simulations; max over t < 600; '*' = unstable
                             # (every row: Table 3; vmax0 column "max_y v(t=0)", section 6.7)
  - {system: OL/LQE, vmax0: 1.0e-4, E0_multiple: 1,     E_max: 1.10e-5, t: 378.6, E_est_max: 9.16e-6, t_est: 383.2}   # Table 3 row 1
  - {system: OL/LQE, vmax0: 7.5e-3, E0_multiple: 5625,  E_max: 1.20e-2, t: 161.2, E_est_max: 3.15e-2, t_est: 204.9}   # Table 3 row 2
  - {system: OL/LQE, vmax0: 1.0e-2, E0_multiple: 10000, E_max: 2.40e-2, t: 124.5, E_est_max: 4.77e-2, t_est: 170.4}   # Table 3 row 3; E_max also section 6.7 (fig. 16)
  - {system: LQR,                   E0_multiple: 1,     E_max: 1.90e-6, t: 187.0}                                     # Table 3 row 4
  - {system: LQR,                   E0_multiple: 10000, E_max: 9.51e-3, t: 89.7}                                      # Table 3 row 5; section 6.7 (fig. 17) rounds to 0.0093
  - {system: LQG,                   E0_multiple: 1,     E_max: 2.12e-6, t: 196.3, E_est_max: 1.79e-6, t_est: 227.7}   # Table 3 row 6
  - {system: LQG,                   E0_multiple: 5625,  E_max: 7.49e-3, t: 173.8, E_est_max: 9.96e-3, t_est: 238.2}   # Table 3 row 7; section 6.7 (fig. 19) "limited to 0.01"
  - {system: LQG,                   E0_multiple: 10000, E_max: 3.12e-2, t: 600, unstable: true, E_est_max: 2.30e-2, t_est: 481.3}  # Table 3 row 8 ('*')
nonlinear_text:
  ol_large_linear_peak: 0.111           # section 6.7 (fig. 16): linear simulation of the 1e4 E0 case
  ol_large_agreement_until: 50          # section 6.7 (fig. 16): linear and non-linear agree up to t ~ 50
  lqr_large_linear_peak: 0.019          # section 6.7 (fig. 17): "the linear value of 0.019"
  lqg_5625_ol_reference_peak: 0.04      # section 6.7 (fig. 19): "open-loop plant ... approximately 0.04 (not shown)"
  onset_erratic: 720                    # section 6.7 (fig. 18): LQG at 1e4 E0, the estimate "diverges
                                        # erratically from time 720 onwards"
