"""Smooth random multi-mode test fields for the finite-volume tests."""

import numpy as np

from poiseuille_control.cfd.fields import Fields, project

BETA = 2.044


def random_solenoidal(g, rng, amp: float):
    """Wavenumbers 0..3 beta, vanishing at the walls, projected to be divergence-free."""
    u = np.zeros((g.ny, g.nz))
    v = np.zeros((g.ny + 1, g.nz))
    w = np.zeros((g.ny, g.nz))
    yc, yf = g.y_centres, g.y_faces[1:-1]
    for m in range(4):
        ec, ef = np.exp(1j * m * BETA * g.z_centres), np.exp(1j * m * BETA * g.z_faces)
        for arr, y, e in ((u, yc, ec), (w, yc, ef)):
            c = rng.normal(size=4) + 1j * rng.normal(size=4)
            arr += amp * np.real(((1 - y**2) * np.polyval(c, y))[:, None] * e)
        c = rng.normal(size=4) + 1j * rng.normal(size=4)
        v[1:-1] += amp * np.real(((1 - yf**2) * np.polyval(c, yf))[:, None] * ec)
    return project(Fields(u, v, w), g)
