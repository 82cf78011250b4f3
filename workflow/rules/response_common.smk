# Constants and helpers of the forcing-response rules (workflow/rules/response.smk); the
# studies' own (SR, MAPS, SCALING, ...) come from studies_common.smk.
RESPONSE = STUDIES["response"]
RESPONSE_PROBES = [list(p) for p in probe_points(MAP_ALPHAS, MAP_BETAS, [PAPER_POINT])]


def response_map_chunks(label):
    """The chunk artefacts of one response map, at the N its checkpoint chose."""

    def inputs(wildcards):
        res = checkpoints.response_map_resolution.get(loop=label, R=MAP_R).output[0]
        N = resolution_N(res)
        beta = label_of(MAPS["beta"])
        return [
            f"{SR}/chunks/response/{label}_map/R{MAP_R}/N{N}/beta{beta}/alpha{number_label(a)}.h5"
            for a in MAP_ALPHAS
        ]

    return inputs


def response_resolution(label):
    return lambda w: checkpoints.response_map_resolution.get(loop=label, R=MAP_R).output[0]


RESPONSE_FIGURES = {
    "study_response_map": (
        REGISTRY["study_response_map"].stem,
        {"map": f"{SR}/response_map.h5"},
        response_resolution("ol"),
    ),
    "study_response_control_map": (
        REGISTRY["study_response_control_map"].stem,
        {"map": f"{SR}/response_control_map.h5"},
        response_resolution(LQR_MAP),
    ),
    "study_response_scaling": (
        REGISTRY["study_response_scaling"].stem,
        {"scaling": f"{SR}/response_scaling.h5"},
        None,
    ),
    "study_response_frequency": (
        REGISTRY["study_response_frequency"].stem,
        {"frequency": f"{SR}/response_frequency.h5"},
        None,
    ),
}


def response_targets():
    return [
        f"{SR}/{stem}.{ext}"
        for stem, _, _ in RESPONSE_FIGURES.values()
        for ext in ("h5", "csv", "png", "pdf")
    ]


def response_scaling_chunk(system, R):
    """The scaling chunk of one system ('ol', 'lqr_r<weight>') at one R."""
    grid = f"alpha{label_of(SCALING['alpha'])}_beta{label_of(SCALING['beta'])}"
    return f"{SR}/chunks/response/scaling/{system}/R{number_label(R)}/{grid}.h5"
