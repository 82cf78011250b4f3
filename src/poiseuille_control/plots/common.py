"""Shared figure plumbing: Agg backend, paper-caption titles, PNG + PDF output."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..atomic import atomic_path  # noqa: E402

CAPTIONS = {
    "fig01": "LQR Diachronic Transient Energy Bound θ vs Control Weight r, for Different "
             "Discretisations N",
    "fig02": "Open-Loop Synchronic Transient Energy Bound ε vs t, N = {N}",
    "fig03": "Open-Loop Bar Chart of Mode Pair Dot Products, N = {N}",
    "fig04": "Open-Loop: Upper Plot - Vorticity Eigenvectors, Lower Plot - Dot Product of "
             "Consecutive X̃ Eigenvectors, N = {N}",
    "fig05": "LQR: Upper Plot - Vorticity Eigenvectors, Lower Plot - Dot Product of "
             "Consecutive X̃ Eigenvectors, N = {N}",
    "fig06": "Open-Loop Upper Bound on Mode Pair Energy Growth E_pair,bound, N = {N}",
    "fig07": "LQR Upper Bound on Mode Pair Energy Growth E_pair,bound, N = {N}",
    "fig08": "Open-Loop Transient Energy E vs t, for Various Discretisations N, from initial "
             "conditions X_worst scaled to E = 1",
    "fig09": "LQR Upper Wall Control U(1) vs t, from initial conditions X_worst scaled to "
             "E = 1, N = {N}",
    "fig10": "LQR Wall Velocity Coefficient, ṽ(y = 1) vs t, from initial conditions X_worst "
             "scaled to E = 1, N = {N}",
    "fig11": "LQR Fluid Depth Transpired on Upper Wall vs t, from initial conditions X_worst "
             "scaled to E = 1, N = {N}",
    "fig12": "LQR Transient Energy E vs t, for Various Discretisations N, from initial "
             "conditions X_worst scaled to E = 1",
    "fig13": "LQE Transient Energy E vs t, from initial conditions X_worst scaled to E = 1, "
             "N = {N}",
    "fig14": "LQE Transient Energy E vs t, for Several Discretisations N, from initial "
             "conditions X_worst scaled to E = 1",
    "fig15": "LQG E vs t, from initial conditions X_worst scaled to E = 1, N = {N}",
    "fig16": "Open-Loop Transient Energy E vs Time t, from initial conditions X_Worst scaled "
             "to Energy 10^4 E_0",
    "fig17": "LQR Transient Energy E vs Time t, from initial conditions X_Worst scaled to "
             "Energy 10^4 E_0",
    "fig18": "LQG Transient Energy E vs Time t, from initial conditions X_Worst scaled to "
             "Energy 10^4 E_0",
    "fig19": "LQG Transient Energy E vs Time t, from initial conditions X_Worst scaled to "
             "Energy 5625 E_0",
}


def caption(name: str, **fields) -> str:
    """The paper's caption of figure ``name`` ('fig08'), with N etc. filled in."""
    return f"Figure {int(name[3:])}. " + CAPTIONS[name].format(**fields)


def titled_figure(name: str, nrows: int = 1, figsize=(8.0, 5.5), **fields):
    """A figure whose title is the paper's caption, wrapped to the figure width."""
    fig, axes = plt.subplots(nrows, 1, figsize=figsize, squeeze=False)
    fig.suptitle("\n".join(textwrap.wrap(caption(name, **fields), 90)), fontsize=10)
    return fig, axes[:, 0]


def save(fig, stem: str | os.PathLike) -> None:
    """Write ``stem``.png and ``stem``.pdf (atomically) and close the figure."""
    stem = Path(stem)
    fig.tight_layout()
    try:
        for ext in ("png", "pdf"):
            with atomic_path(stem.with_suffix(f".{ext}")) as tmp:
                fig.savefig(tmp, dpi=120, format=ext)
    finally:
        plt.close(fig)
