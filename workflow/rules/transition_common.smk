# Constants and helpers of the transition rules (workflow/rules/transition.smk).
import math

from poiseuille_control.workflow.verify import CHECKPOINT_SUFFIX

TRANSITION = config["transition"]
TR = f"{RESULTS}/studies/transition"
TR_CONTROLLERS = TRANSITION["controllers"]
TR_DISTURBANCES = list(TRANSITION["disturbances"])


TR_FINE_CONTROLLERS = TRANSITION.get("fine_controllers", TR_CONTROLLERS)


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


def transition_start(wildcards):
    """Where a search starts: the fine search from its base search's bracket; a controlled
    base search from the open loop's (if ``bracket.controlled_margin`` is set and the open
    loop is searched); else from ``E_low``, ``E_high``."""
    if wildcards.resolution == "fine":
        return {"start_from": f"{TR}/{wildcards.controller}_{wildcards.disturbance}_base.h5"}
    if transition_margin(wildcards) is not None:
        return {"start_from": f"{TR}/ol_{wildcards.disturbance}_base.h5"}
    return {}


def transition_margin(wildcards):
    """The widening of the start bracket (None: the stage's default, ``rel_width``)."""
    margin = TRANSITION["bracket"].get("controlled_margin")
    controlled = wildcards.controller != "ol" and "ol" in TR_CONTROLLERS
    if wildcards.resolution == "base" and controlled and margin is not None:
        return margin
    return None
