"""Figures 3-7 (section 6.3): mode pair dot products, eigenvectors and pair energy bounds.

Each function takes the dict of :func:`poiseuille_control.modes.modal_analysis` (OL for
figures 3, 4 and 6; LQR for 5 and 7) and an output path stem, and writes stem.png and
stem.pdf titled with the paper's caption.
"""

from __future__ import annotations

import os
import textwrap

import numpy as np
from matplotlib.colors import LogNorm
from numpy.typing import NDArray

from .common import caption, plt, save

PROFILE_MODES = 10
LOG_RANGE = 1e-6  # pair bounds below this times the largest are shown as the floor colour


def _title(fig, name: str, N: int) -> None:
    fig.suptitle("\n".join(textwrap.wrap(caption(name, N=N), 90)), fontsize=10)


def _bars(ax, values: NDArray, zlabel: str) -> None:
    """3-D bar chart of a square matrix indexed by mode numbers from 1."""
    n = values.shape[0]
    i, j = np.meshgrid(np.arange(1, n + 1), np.arange(1, n + 1), indexing="ij")
    dz = values.ravel()
    colours = plt.get_cmap("viridis")(dz / dz.max() if dz.max() > 0 else dz)
    ax.bar3d(i.ravel() - 0.4, j.ravel() - 0.4, np.zeros_like(dz), 0.8, 0.8, dz,
             color=colours, shade=True, linewidth=0)
    ax.set_xlabel("mode i")
    ax.set_ylabel("mode j")
    ax.set_zlabel(zlabel, labelpad=12)
    ax.ticklabel_format(axis="z", style="sci", scilimits=(-3, 4))
    ax.set_xlim(0.5, n + 0.5)
    ax.set_ylim(0.5, n + 0.5)
    ax.view_init(elev=40, azim=-105)


def figure3(data: dict, path: str | os.PathLike) -> None:
    """Open-loop |psi_i . psi_j| (eq. 36) of modes 1..25 as 3-D bars."""
    fig = plt.figure(figsize=(8.0, 6.5))
    _title(fig, "fig03", data["N"])
    ax = fig.add_subplot(projection="3d")
    _bars(ax, np.asarray(data["dot_products"]), r"$|\psi_i \cdot \psi_j|$")
    save(fig, path)


def _eigenvectors_and_dots(data: dict, path: str | os.PathLike, name: str) -> None:
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8.0, 8.0))
    _title(fig, name, data["N"])
    y, eta = np.asarray(data["y"]), np.asarray(data["eta"])
    lam = np.asarray(data["eigenvalues"])
    for k in range(min(PROFILE_MODES, eta.shape[0])):
        top.plot(y, eta[k].real, lw=1.2, label=rf"{k + 1}: $\lambda$ = {lam[k].real:.3e}")
    top.set_xlabel("y")
    top.set_ylabel(r"Re $\tilde{\eta}(y)$ (unit-energy eigenvector)")
    top.axhline(0.0, color="0.6", lw=0.5)
    top.legend(fontsize=7, ncol=2, title="mode", title_fontsize=7)
    dots = np.asarray(data["consecutive_dot_products"])
    modes = np.arange(1, dots.size + 1)
    bottom.plot(modes, dots, "o-", ms=4)
    bottom.set_xlabel("mode i")
    bottom.set_ylabel(r"$|\psi_i \cdot \psi_{i+1}|$")
    bottom.set_ylim(-0.02, 1.05)
    bottom.set_xticks(modes)
    bottom.tick_params(axis="x", labelsize=7)
    bottom.grid(alpha=0.3)
    save(fig, path)


def figure4(data: dict, path: str | os.PathLike) -> None:
    """Open loop: vorticity eigenvectors (upper), consecutive X~ dot products (lower)."""
    _eigenvectors_and_dots(data, path, "fig04")


def figure5(data: dict, path: str | os.PathLike) -> None:
    """LQR: vorticity eigenvectors (upper), consecutive X~ dot products (lower)."""
    _eigenvectors_and_dots(data, path, "fig05")


def _pair_bounds(data: dict, path: str | os.PathLike, name: str) -> None:
    n = len(data["mode_numbers"])
    bounds = np.asarray(data["pair_bounds"])[:n, :n]
    fig = plt.figure(figsize=(13.0, 6.3))
    _title(fig, name, data["N"])
    ax3d = fig.add_subplot(1, 2, 1, projection="3d")
    _bars(ax3d, bounds, r"$E_{pair,bound}$")
    ax = fig.add_subplot(1, 2, 2)
    top = bounds.max()
    floor = top * LOG_RANGE if top > 0 else 1.0
    image = ax.imshow(np.maximum(bounds, floor), origin="lower", cmap="viridis",
                      norm=LogNorm(vmin=floor, vmax=max(top, floor * 10)),
                      extent=(0.5, n + 0.5, 0.5, n + 0.5))
    fig.colorbar(image, ax=ax, label=r"$E_{pair,bound}$ (log scale)")
    i, j = (int(k) for k in data["largest_pair"])
    if i <= n and j <= n:
        ax.annotate(f"largest: ({i}, {j}) = {bounds[i - 1, j - 1]:.3g}", xy=(j, i),
                    xytext=(n * 0.35, n * 0.9), color="white", fontsize=9,
                    arrowprops={"arrowstyle": "->", "color": "white"})
    ax.set_xlabel("mode j")
    ax.set_ylabel("mode i")
    save(fig, path)


def figure6(data: dict, path: str | os.PathLike) -> None:
    """Open-loop E_pair,bound (section 5.1) of modes 1..25: 3-D bars and log-scale image."""
    _pair_bounds(data, path, "fig06")


def figure7(data: dict, path: str | os.PathLike) -> None:
    """LQR E_pair,bound (section 5.1) of modes 1..25: 3-D bars and log-scale image."""
    _pair_bounds(data, path, "fig07")
