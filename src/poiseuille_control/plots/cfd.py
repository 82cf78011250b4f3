"""Figures 16-19: non-linear (finite-volume) against linear energy histories (section 6.7)."""

from __future__ import annotations

import numpy as np

from .common import common_time_range, fit_log_ylim, save, titled_figure

_ONSET = {"E_mesh": "sustained growth of $E$",  # cfd.stability's signals
          "wall_velocity": "sustained growth of the wall velocity",
          "energy ceiling": "energy ceiling reached, run stopped"}


def _nonlinear_vs_linear(name: str, data: dict, stem, states: bool = False) -> None:
    """Both simulations on the time range both cover (the linear run is scaled to the
    non-linear run's initial energy)."""
    run, linear = data["run"], data["linear"]
    attrs = run["attrs"]
    unstable = str(attrs.get("status")) == "unstable"
    # a run stopped at the energy ceiling ends early: the linear curve still runs on
    stopped = unstable and str(attrs.get("onset_signal")) == "energy ceiling"
    t_end = (float(linear["t"][-1]) if stopped
             else common_time_range(run["t"], linear["t"]))
    nl, lin = run["t"] <= t_end, linear["t"] <= t_end
    E_start = float(run["E_mesh"][0])
    fig, (ax,) = titled_figure(name)
    curves = {"non-linear $E$ (mesh integration, eq. 9)": (run["t"], run["E_mesh"], nl,
                                                         {"color": "k", "lw": 2}),
              "linear simulation $E$": (linear["t"], E_start * linear["E"], lin,
                                        {"color": "C0", "ls": "--"})}
    if states and "E_states" in run:
        curves[r"non-linear state-projected $\mathbf{X}^T\mathbf{Q}\mathbf{X}$ (eq. 19)"] = (
            run["t"], run["E_states"], nl, {"color": "C2", "ls": ":", "lw": 1.8})
    if "E_est" in run:
        curves["non-linear estimated $E_{est}$"] = (run["t"], run["E_est"], nl,
                                                    {"color": "C3"})
    if "E_est" in linear:
        curves["linear estimated $E_{est}$"] = (linear["t"], E_start * linear["E_est"], lin,
                                                {"color": "C1", "ls": "--"})
    for label, (t, E, keep, style) in curves.items():
        ax.plot(t[keep], E[keep], label=label, **style)
    if unstable:
        onset = float(attrs.get("onset", run["t"][-1]))
        onset = onset if np.isfinite(onset) else float(run["t"][-1])
        ax.axvline(onset, color="0.4", ls=":", lw=1,
                   label=f"non-linear run unstable from $t$ = {onset:g} "
                         f"({_ONSET.get(str(attrs.get('onset_signal')), 'run stopped')})")
    # the mesh energy sets the range; estimates rise into it from zero
    floor = np.nanmin(run["E_mesh"][nl])
    fit_log_ylim(ax, [E[keep][E[keep] >= floor / 10] for _, E, keep, _ in curves.values()])
    ax.set_xlim(0.0, t_end)
    ax.set_xlabel("$t$")
    ax.set_ylabel("transient energy $E$")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)  # off the data
    save(fig, stem)


def figure16(data: dict, stem) -> None:
    """Open loop (with LQE observing) from 10^4 E_0."""
    _nonlinear_vs_linear("fig16", data, stem)


def figure17(data: dict, stem) -> None:
    """LQR from 10^4 E_0, with the energy of the projected states."""
    _nonlinear_vs_linear("fig17", data, stem, states=True)


def figure18(data: dict, stem) -> None:
    """LQG from 10^4 E_0."""
    _nonlinear_vs_linear("fig18", data, stem)


def figure19(data: dict, stem) -> None:
    """LQG from 5625 E_0."""
    _nonlinear_vs_linear("fig19", data, stem)
