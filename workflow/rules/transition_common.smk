# Constants and helpers of the transition rules (workflow/rules/transition.smk).
import math

from poiseuille_control.cfd.dns.box import Box
from poiseuille_control.cfd.dns.transition import wave_indices
from poiseuille_control.workflow.verify import CHECKPOINT_SUFFIX

TRANSITION = config["transition"]
TR = f"{RESULTS}/studies/transition"
TR_CONTROLLERS = TRANSITION["controllers"]
TR_DISTURBANCES = list(TRANSITION["disturbances"])


TR_FINE_CONTROLLERS = TRANSITION.get("fine_controllers", TR_CONTROLLERS)
TR_MIN_GROWTH = {  # the min-growth designs' options (docs/min_growth.md)
    "order": config["studies"]["min_growth"]["order"],
    "starts": config["studies"]["min_growth"]["starts"],
    "max_rounds": config["studies"]["min_growth"]["rounds"],
    "decay_floor": config["studies"]["min_growth"]["decay_floor"],
}


def transition_resolutions(disturbance, controller):
    """'base' (grid), and 'fine' (fine_grid: the resolution uncertainty) if configured for
    the disturbance and the controller (``fine_controllers``, default: all)."""
    d = TRANSITION["disturbances"][disturbance]
    fine = "fine_grid" in d and controller in TR_FINE_CONTROLLERS
    return ["base", "fine"] if fine else ["base"]


def transition_searches():
    """Every bisection's artefact: per controller, disturbance and resolution."""
    return [
        f"{TR}/{c}_{d}_{res}.h5"
        for c in TR_CONTROLLERS
        for d in TR_DISTURBANCES
        for res in transition_resolutions(d, c)
    ]


def transition_box(disturbance, resolution="base"):
    """The DNS box of a disturbance: its wave is the box's fundamental (kx, kz)."""
    d = TRANSITION["disturbances"][disturbance]
    grid = d["fine_grid" if resolution == "fine" else "grid"]
    Lx = d["Lx"] if disturbance == "vortices" else 2 * math.pi / d["alpha"]
    return {"Lx": Lx, "Lz": 2 * math.pi / d["beta"], **grid}


def transition_dt(resolution):
    """The time step: ``fine_dt`` (if set) for the fine search, else ``dt``."""
    return TRANSITION.get("fine_dt", TRANSITION["dt"]) if resolution == "fine" else TRANSITION["dt"]


def transition_waves(controller, disturbance):
    """The controlled waves' indices (i, j) of a case, the disturbance's first (none in open
    loop): its own waves, or every wave up to ``control_cutoff``."""
    if controller == "ol":
        return []
    cut = TRANSITION.get("control_cutoff")
    box = Box(reynolds=TRANSITION["reynolds"], **transition_box(disturbance))
    return wave_indices(box, disturbance, None if cut is None else (cut["kx"], cut["kz"]))


def transition_start(wildcards):
    """A search's inputs: its waves' gain artefacts, and where it starts: the fine search
    from its base search's bracket; a controlled base search from the open loop's (if
    ``bracket.controlled_margin`` is set and the open loop is searched); else from
    ``E_low``, ``E_high``."""
    c, d = wildcards.controller, wildcards.disturbance
    waves = transition_waves(c, d)
    inputs = {"gains": [f"{TR}/gains/{c}_{d}_{i}_{j}.h5" for i, j in waves]} if waves else {}
    if wildcards.resolution == "fine":
        return inputs | {"start_from": f"{TR}/{c}_{d}_base.h5"}
    if transition_margin(wildcards) is not None:
        return inputs | {"start_from": f"{TR}/ol_{d}_base.h5"}
    return inputs


def transition_margin(wildcards):
    """The widening of the start bracket (None: the stage's default, ``rel_width``)."""
    margin = TRANSITION["bracket"].get("controlled_margin")
    controlled = wildcards.controller != "ol" and "ol" in TR_CONTROLLERS
    if wildcards.resolution == "base" and controlled and margin is not None:
        return margin
    return None
