# Constants and helpers of the min-growth rules (workflow/rules/min_growth.smk); the studies'
# own (SR, MAPS, ...) come from studies_common.smk.

MG = STUDIES["min_growth"]
MGR = f"{SR}/min_growth"
MG_CFD = MG["cfd"]
MG_LOOPS = ["mingrowth", "mingrowth_of"]
MG_MODEL = dict(
    alpha=CASE["alpha"],
    beta=CASE["beta"],
    reynolds=CASE["reynolds"],
    outputs=config["outputs"],
    shear_stress=config["shear_stress"],
    discretisation=config["discretisation"],
)


def min_growth_cfd_inputs(wildcards):
    """A min-growth CFD run reads the production model, E_0 and the design artefact (its
    gains K_complex, L_complex and the min-growth loop's X_worst)."""
    design = f"{MGR}/design_N{N_PROD}.h5"
    return {
        "model_path": f"{RESULTS}/models/N{N_PROD}.h5",
        "reference_path": f"{RESULTS}/bounds/open_loop_N{N_PROD}.h5",
        "bound_path": design,
        "lqr_path": design,
        "lqe_path": design,
    }


MG_CFD_PARAMS = CFD_RUN_PARAMS | {"t_end": MG_CFD["t_end"]}


def mg_member_grid(wc):
    return CONV["grids"][int(wc.i)] if wc.kind == "grid" else CFD["grid"]


def mg_member_dt(wc):
    return CONV["dt"][int(wc.i)] if wc.kind == "dt" else CFD["dt"]


def beyond_table3_inputs():
    """Every min-growth production run and its study members, named as cfd_tables reads."""
    inputs = {}
    for loop in MG_LOOPS:
        for m in MG_CFD["runs"]:
            run = run_name(loop, m)
            inputs[run] = f"{MGR}/cfd/{run}.h5"
            for kind, members in (("grid", CONV["grids"]), ("dt", CONV["dt"])):
                for i in range(len(members)):
                    inputs[study_input(run, kind, i)] = f"{MGR}/cfd/convergence/{run}_{kind}_{i}.h5"
    return inputs


MG_LQG = run_name("lqg", max(MG_CFD["runs"]))  # config_checks: it is in cfd.runs
MG_FIGURES = {
    "study_min_growth_tradeoff": (
        REGISTRY["study_min_growth_tradeoff"].stem,
        {"tradeoff": f"{MGR}/tradeoff.h5"},
    ),
    "study_unavoidable_rate": (
        REGISTRY["study_unavoidable_rate"].stem,
        {"map": f"{MGR}/unavoidable_rate_map.h5"},
    ),
    "study_beyond_lqg": (
        REGISTRY["study_beyond_lqg"].stem,
        {
            "lqg": f"{RESULTS}/cfd/{MG_LQG}.h5",
            **{loop: f"{MGR}/cfd/{run_name(loop, max(MG_CFD['runs']))}.h5" for loop in MG_LOOPS},
        },
    ),
}


def min_growth_targets():
    figures = [f"{SR}/{stem}.{ext}" for stem, _ in MG_FIGURES.values() for ext in ("png", "pdf")]
    tables = [f"{SR}/beyond_table3.{ext}" for ext in ("csv", "md")]
    tables += [f"{MGR}/tradeoff.md", f"{SR}/min_growth.md", f"{SR}/min_growth.csv"]
    return figures + tables
