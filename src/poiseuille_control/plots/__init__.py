"""Figures of the paper (one module per group, each function writing PNG and PDF).

``FIGURES['figNN'](data, stem)`` draws figure NN from ``data``, a mapping of input names to
artefact contents (datasets plus an ``attrs`` entry).
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module

_LOCATIONS = {
    "fig01": ("bounds", "figure1"),
    "fig02": ("bounds", "figure2"),
    "fig03": ("modes", "figure3"),
    "fig04": ("modes", "figure4"),
    "fig05": ("modes", "figure5"),
    "fig06": ("modes", "figure6"),
    "fig07": ("modes", "figure7"),
    "fig08": ("linsim", "figure8"),
    "fig09": ("linsim", "figure9"),
    "fig10": ("linsim", "figure10"),
    "fig11": ("linsim", "figure11"),
    "fig12": ("linsim", "figure12"),
    "fig13": ("linsim", "figure13"),
    "fig14": ("linsim", "figure14"),
    "fig15": ("linsim", "figure15"),
    "fig16": ("cfd", "figure16"),
    "fig17": ("cfd", "figure17"),
    "fig18": ("cfd", "figure18"),
    "fig19": ("cfd", "figure19"),
    "fig_lqe_sweep": ("bounds", "figure_lqe_sweep"),
    "study_growth_map": ("studies", "growth_map_figure"),
    "study_control_map": ("studies", "control_map_figure"),
    "study_scaling": ("studies", "scaling_figure"),
    "study_robustness": ("studies", "robustness_figure"),
    "study_min_growth_tradeoff": ("min_growth", "tradeoff_figure"),
    "study_unavoidable_rate": ("min_growth", "unavoidable_rate_figure"),
    "study_beyond_lqg": ("min_growth", "beyond_lqg_figure"),
    "study_response_map": ("response", "response_map_figure"),
    "study_response_control_map": ("response", "response_control_map_figure"),
    "study_response_scaling": ("response", "response_scaling_figure"),
    "study_response_frequency": ("response", "response_frequency_figure"),
}


# The one list of figures: the paper's (workflow/rules/figures.smk makes a rule for each) and
# the studies' (drawn by the studies' own rules).
FIGURE_NAMES: tuple[str, ...] = tuple(_LOCATIONS)
PAPER_FIGURES: tuple[str, ...] = tuple(n for n in _LOCATIONS if not n.startswith("study_"))


class _Registry(dict):
    def __missing__(self, name: str) -> Callable:
        if name not in _LOCATIONS:
            raise KeyError(f"unknown figure {name!r}")
        module, function = _LOCATIONS[name]
        draw = getattr(import_module(f"{__name__}.{module}"), function)
        if module == "modes":  # these take the one modal-analysis artefact itself
            self[name] = lambda data, stem: draw(_single(data), stem)
        else:
            self[name] = draw
        return self[name]


def _single(data: dict) -> dict:
    (only,) = data.values()
    return {**only["attrs"], **{k: v for k, v in only.items() if k != "attrs"}}


FIGURES: dict[str, Callable] = _Registry()
