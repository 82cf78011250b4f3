"""Independent non-linear finite-volume Navier-Stokes solver (paper section 5.2).

Second-order staggered (MAC) finite volumes in the (y, z) plane for streamwise-constant
perturbations of plane Poiseuille flow with wall transpiration, integrated by a projection method
(Crank-Nicolson + Adams-Bashforth-2, FFT/eigenbasis Poisson solver). It shares no code or basis
functions with the spectral (Chebyshev) model used for controller synthesis, so it is an
independent check of the linear results.
"""

from .fields import (
    Fields,
    divergence,
    fields_from_profiles,
    fourier_profiles,
    kinetic_energy,
    mode_energy,
    project,
    sample_profiles,
    wall_shear,
)
from .grid import Grid, make_grid
from .poisson import PoissonSolver
from .run import Controller, RunResult, run_simulation
from .solver import ChannelSolver

__all__ = [
    "ChannelSolver",
    "Controller",
    "Fields",
    "Grid",
    "PoissonSolver",
    "RunResult",
    "divergence",
    "fields_from_profiles",
    "fourier_profiles",
    "kinetic_energy",
    "make_grid",
    "mode_energy",
    "project",
    "run_simulation",
    "sample_profiles",
    "wall_shear",
]
