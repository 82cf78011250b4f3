"""Figures 1 and 2: diachronic bound against r, synchronic bound against t (section 6.1, 6.3)."""

from __future__ import annotations

import json

import numpy as np

from .common import plt, save, titled_figure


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


def figure_lqe_sweep(data: dict, stem) -> None:
    """Beyond the paper: theta_Est under both definitions and the slowest estimator pole
    against s, several N (section 6.2 picks s = 2^-6 as "close to the lowest" theta_Est)."""
    fig, axes = plt.subplots(3, 1, figsize=(8.0, 10.0), sharex=True)
    fig.suptitle("LQE from X_worst with zero initial estimates, against s:\n"
                 r"$\theta_{Est}$ as peak $E_{est}$ (adopted), as peak $E_{error}$ (§5.1), "
                 "and the slowest estimator pole", fontsize=10)
    for N, d in _by_N(data):
        for kind, style in zip(json.loads(d["attrs"]["kinds"]), ("-", "--"), strict=False):
            label = f"{kind}, N = {N}"
            axes[0].loglog(d["s"], d[f"{kind}/theta_est"], style, marker="o", ms=3, label=label)
            axes[1].loglog(d["s"], d[f"{kind}/theta_error"], style, marker="o", ms=3,
                           label=label)
            axes[2].semilogx(d["s"], d[f"{kind}/slowest_pole"], style, marker="o", ms=3,
                             label=label)
    axes[0].set_ylabel(r"$\max_t E_{est}$")
    axes[1].set_ylabel(r"$\max_t E_{error}$")
    axes[2].set_ylabel(r"$\max\,\mathrm{Re}\,\lambda(A - LC)$")
    axes[2].set_xlabel("measurement noise weight $s$")
    for ax in axes:
        ax.axvline(2.0**-6, color="0.5", lw=0.8, ls=":")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7, ncol=2, loc="best")
    save(fig, stem)
