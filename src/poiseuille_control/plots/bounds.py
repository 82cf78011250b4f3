"""Figures 1 and 2: diachronic bound against r, synchronic bound against t (section 6.1, 6.3)."""

from __future__ import annotations

import numpy as np

from .common import save, titled_figure


def _by_N(data: dict) -> list[tuple[int, dict]]:
    return sorted(((int(d["attrs"]["N"]), d) for d in data.values()), key=lambda item: item[0])


def figure1(data: dict, stem) -> None:
    """theta_LQR vs r for several N; ``data`` maps names to lqr_sweep artefacts."""
    fig, (ax,) = titled_figure("fig01")
    for N, d in _by_N(data):
        ax.loglog(d["r"], d["theta"], "o-", ms=4, label=f"N = {N}")
    ax.set_xlabel("control weight r")
    ax.set_ylabel("diachronic transient energy bound θ")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    save(fig, stem)


def figure2(data: dict, stem) -> None:
    """epsilon(t) with the Frobenius upper and lower bounds; ``data['bound']``."""
    d = data["bound"]
    fig, (ax,) = titled_figure("fig02", N=int(d["attrs"]["N"]))
    ax.semilogy(d["t"], d["frobenius_upper"], "--", label="‖Φ(t)‖²_F (upper bound)")
    ax.semilogy(d["t"], d["epsilon"], "-", lw=2, label="ε(t) = σ̄²(Φ(t))")
    ax.semilogy(d["t"], d["frobenius_lower"], ":", label="‖Φ(t)‖²_F / n (lower bound)")
    ax.plot([float(d["t_max"])], [float(d["theta"])], "k*", ms=10,
            label=f"θ = {float(d['theta']):.2f} at t = {float(d['t_max']):.2f}")
    ax.set_xlabel("t")
    ax.set_ylabel("synchronic transient energy bound ε")
    ax.set_ylim(bottom=max(np.min(d["frobenius_lower"]) * 0.5, 1e-3))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    save(fig, stem)
