"""The sustained-exponential-growth criterion on synthetic histories."""

import numpy as np
import pytest

from poiseuille_control.cfd.stability import GrowthCriterion, growth_onset, instability_onset

T = np.arange(0.0, 1000.0 + 1e-9, 0.5)  # the runs' sampling: every 10 steps of dt = 0.05


def lift_up(t, t_peak=190.0):
    """Transient growth of a stable loop: E ~ t^2 early, peak at t_peak, slow decay after."""
    return 1e-9 * (1.0 + (t / 2.0) ** 2) * np.exp(-2.0 * t / t_peak)


def test_exponential_growth_is_found_where_it_starts():
    onset = 700.0  # a stable transient, then doubling every 10 time units from t = 700
    q = np.where(T <= onset, lift_up(T), lift_up(onset) * np.exp(0.07 * (T - onset)))
    found = growth_onset(T, q)
    assert found == pytest.approx(onset, abs=1.0)


@pytest.mark.parametrize("t_peak", [90.0, 190.0, 400.0, 1e9])
def test_transient_growth_of_a_stable_loop_is_not_an_instability(t_peak):
    assert growth_onset(T, lift_up(T, t_peak)) is None  # 1e9: pure t^2 growth, x 2.5e5


def test_power_law_growth_up_to_t_squared_and_slow_exponentials_are_not_instabilities():
    # t^2 over a window starting at any t0 has too few e-foldings or a falling rate ...
    assert growth_onset(T, (1.0 + T) ** 2) is None
    assert growth_onset(T, (1.0 + T) ** 2.1) is None
    assert growth_onset(T, (1.0 + T) ** 3) is not None  # the limit of the criterion
    # ... and so does slow exponential growth (here 0.01 per unit time, < 2 e-folds in 40)
    assert growth_onset(T, np.exp(0.01 * T)) is None
    assert growth_onset(T, np.exp(0.06 * T)) == pytest.approx(0.0)


def test_a_zero_crossing_then_exponential_growth_starts_at_the_crossing():
    # wall velocity amplitude of a complex signal decaying through zero, then growing
    v = 2e-3 * np.exp(-0.01 * T) * np.cos(np.pi * T / 1390.0) + 1e-7 * np.exp(
        0.07 * np.clip(T - 695.0, 0.0, None))
    amplitude = np.abs(v)
    found = growth_onset(T, amplitude)
    assert found == pytest.approx(T[np.argmin(amplitude[(T > 600) & (T < 800)]) +
                                    np.searchsorted(T, 600.0, side="right")], abs=1.0)
    assert 680.0 < found < 710.0


def test_noise_and_a_blown_up_tail_are_tolerated():
    rng = np.random.default_rng(0)
    noisy = lift_up(T) * np.exp(0.05 * rng.standard_normal(T.size))
    assert growth_onset(T, noisy) is None
    blown = lift_up(T)
    blown[-10:] = [np.inf] * 5 + [np.nan] * 5
    assert growth_onset(T, blown) is None


def test_the_earliest_signal_wins():
    wall = np.where(T < 500, 1e-3, 1e-3 * np.exp(0.07 * (T - 500)))
    energy = np.where(T < 600, 1e-2, 1e-2 * np.exp(0.05 * (T - 600)))
    history = {"t": T, "E_mesh": energy, "vu": wall + 0j, "vl": -1j * wall}
    onset, signal = instability_onset(history)
    assert signal == "wall_velocity" and onset == pytest.approx(500.0, abs=0.5)
    still = {"t": T, "E_mesh": lift_up(T), "vu": np.zeros(T.size, complex),
             "vl": np.zeros(T.size, complex)}
    assert instability_onset(still) is None  # open loop: the walls never move


def test_short_histories_and_bad_parameters():
    assert growth_onset(T[:50], np.exp(T[:50])) is None  # shorter than one window
    with pytest.raises(ValueError, match="window"):
        GrowthCriterion(window=0.0)
    with pytest.raises(ValueError, match="max_rate_ratio"):
        GrowthCriterion(max_rate_ratio=0.5)
