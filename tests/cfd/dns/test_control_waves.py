"""Control of every wave of the box up to a cut-off (config ``transition.control_cutoff``)."""

import math

import numpy as np
import pytest

from poiseuille_control.cfd.dns.box import Box
from poiseuille_control.cfd.dns.transition import (
    WaveDesign,
    control_waves,
    make_case,
    wave_indices,
)
from poiseuille_control.errors import InvalidValueError

BOX = Box(Lx=2 * math.pi, Lz=math.pi, nx=8, ny=24, nz=8, reynolds=2000.0)


def test_the_waves_up_to_a_cutoff_each_once():
    waves = control_waves(BOX, 1, 2)
    indices = [(round(kx), round(kz / 2)) for kx, kz in waves]  # Lx = 2 pi, Lz = pi
    assert indices == [(0, 1), (0, 2), (1, -2), (1, -1), (1, 0), (1, 1), (1, 2)]
    # (0, 0) is the mean flow; (0, -j) is the conjugate of (0, j) in a real field
    assert (0, 0) not in indices and (0, -1) not in indices
    assert len(control_waves(BOX, 0, 1)) == 1


def test_a_cases_waves_put_the_disturbances_own_first():
    assert wave_indices(BOX, "vortices") == [(0, 1)]
    assert wave_indices(BOX, "oblique") == [(1, 1), (1, -1)]  # and its mirror
    assert wave_indices(BOX, "oblique", both_waves=False) == [(1, 1)]
    cut = wave_indices(BOX, "oblique", (1, 2))
    assert cut[0] == (1, 1) and sorted(cut) == sorted(
        (round(kx), round(kz / 2)) for kx, kz in control_waves(BOX, 1, 2))
    with pytest.raises(InvalidValueError, match="disturbance"):
        wave_indices(BOX, "puffs")


def test_gains_designed_elsewhere_are_used_one_per_wave():
    """make_case(designs=...): the workflow's gain artefacts, not a design of its own."""
    box = Box(Lx=2 * math.pi, Lz=math.pi, nx=8, ny=24, nz=8, reynolds=2000.0)
    own = make_case(box, "oblique", "lqr", N=12)
    doubled = [WaveDesign(2 * K) for _, K in own.controlled]
    case = make_case(box, "oblique", "lqr", N=12, designs=doubled)
    np.testing.assert_array_equal(case.K_complex, 2 * own.K_complex)
    np.testing.assert_array_equal(case.extra_modes[0][1], 2 * own.extra_modes[0][1])
    assert case.extra_modes[0][0].params.beta == -2.0  # the mirror wave (1, -1)
    with pytest.raises(InvalidValueError, match="1 wave designs for 2"):
        make_case(box, "oblique", "lqr", N=12, designs=doubled[:1])


@pytest.mark.parametrize("cutoff", [(0, 0), (-1, 1), (4, 1), (1, 4)])
def test_a_cutoff_outside_the_grid_or_empty_is_refused(cutoff):
    with pytest.raises(InvalidValueError, match="cut-off"):
        control_waves(BOX, *cutoff)


def test_a_wave_outside_the_disturbance_is_controlled_like_the_models_closed_loop():
    """Linear regime: a (1, 0) wave (not the vortices') under the cut-off's LQR decays like
    that wave's model closed loop; the vortices' own wave is first and at rest."""
    pytest.importorskip("dedalus", reason="Dedalus 3 not installed (make install-dns)")
    from poiseuille_control.cfd.dns import build_flow, mode_state, simulate
    from poiseuille_control.cfd.dns._library import (
        open_loop_bound,
        simulate_open_loop,
        simulate_state_feedback,
    )
    from poiseuille_control.cfd.dns.transition import make_case

    box = Box(Lx=2 * math.pi, Lz=2 * math.pi / 2.044, nx=8, ny=48, nz=8, reynolds=2000.0)
    case = make_case(box, "vortices", "lqr", N=40, r=4.0, control_cutoff=(1, 1))
    assert len(case.controlled) == len(control_waves(box, 1, 1)) == 4
    assert case.controlled[0][0].params.alpha == 0.0  # the disturbance's wave first
    model, K = next((m, K) for m, K in case.controlled
                    if m.params.alpha == 1.0 and m.params.beta == 0.0)
    x0 = open_loop_bound(model).x_worst
    initial = mode_state(model, x0, 1e-6)
    flow = build_flow(box, initial)
    run = simulate(box, initial, case.feedback(flow, 0.02), dt=0.02, t_end=5.0,
                   sample_every=50, flow=flow)
    closed = simulate_state_feedback(model, K, x0, 1.0, 5.0)["E"]
    opened = simulate_open_loop(model, x0, 1.0, 5.0)["E"]
    # the DNS holds r = -K x over each step, the model is continuous: first order in dt
    # (measured 3.5e-3 at dt = 0.05, 1.4e-3 at 0.02, with this strong r = 4)
    np.testing.assert_allclose(run["E"] / run["E"][0], closed / closed[0], rtol=2e-3)
    assert abs(closed[-1] - opened[-1]) > 0.05 * opened[-1]  # control visibly acts
