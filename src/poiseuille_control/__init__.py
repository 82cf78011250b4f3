"""Linear quadratic control of plane Poiseuille flow (McKernan, Whidborne & Papadakis 2007)."""

__version__ = "0.1.0"
