# Studies beyond the paper (issue 12), `make studies`: growth and control maps over
# (alpha, beta), Reynolds scaling of the worst pair, off-design robustness of the paper's
# LQR and LQG.  Every study runs as chunks, each its own job whose artefact path spells
# out the parameters it was computed with, so a changed grid or N reruns only the chunks
# it changes; N comes from a convergence check (a checkpoint) that the chunk paths carry.
import os

from poiseuille_control.studies import axis, axis_label, number_label, probe_points
from poiseuille_control.study_stages import resolution_N

STUDIES = config["studies"]
SR = f"{RESULTS}/studies"
MAPS = STUDIES["maps"]
SCALING = STUDIES["scaling"]
ROBUST = STUDIES["robustness"]
CANDIDATES = sorted(STUDIES["N_candidates"])
TOLERANCE = STUDIES["tolerance"]


def axis_of(spec):
    return axis(spec["start"], spec["stop"], spec["num"])


def label_of(spec):
    return axis_label(spec["start"], spec["stop"], spec["num"])


MAP_ALPHAS, MAP_BETAS = axis_of(MAPS["alpha"]), axis_of(MAPS["beta"])
MAP_R = number_label(MAPS["reynolds"])
LQR_MAP = f"lqr_r{number_label(MAPS['r'])}"
PAPER_POINT = (CASE["alpha"], CASE["beta"])
SCALING_SYSTEMS = {"ol": SCALING["reynolds"],
                   f"lqr_r{number_label(SCALING['r'])}":
                       SCALING["reynolds"] + SCALING["lqr_supercritical"]}
ROBUST_R = sorted(set(map(float, axis_of(ROBUST["reynolds"]))) | {float(ROBUST["design_reynolds"])})
DESIGN = {"alpha": CASE["alpha"], "beta": CASE["beta"], "reynolds": ROBUST["design_reynolds"],
          "r": config["lqr"]["r"], "s": config["lqe"]["s"],
          "process_noise": config["lqe"]["process_noise"], "outputs": config["outputs"],
          "shear_stress": config["shear_stress"]}

wildcard_constraints:
    system=r"ol|lqr_r[0-9.e+-]+",
    R=r"[0-9.e+-]+",
    N=r"\d+",
    alpha=r"[0-9.e+-]+",
    axis=r"[0-9.e+-]+x\d+",


def system_and_r(label):
    """'ol' -> ('ol', None); 'lqr_r128' -> ('lqr', 128.0)."""
    return ("ol", None) if label == "ol" else ("lqr", float(label[len("lqr_r"):]))


def map_chunks(label):
    """The chunk artefacts of one map, at the N its resolution checkpoint chose."""
    def inputs(wildcards):
        res = checkpoints.study_map_resolution.get(system=label, R=MAP_R).output[0]
        N = resolution_N(res)
        beta = label_of(MAPS["beta"])
        return [f"{SR}/chunks/{label}_map/R{MAP_R}/N{N}/beta{beta}/alpha{number_label(a)}.h5"
                for a in MAP_ALPHAS]
    return inputs


def robustness_chunks(wildcards):
    N = resolution_N(checkpoints.robustness_resolution.get().output[0])
    return {"design": f"{SR}/chunks/robustness/design_N{N}.h5",
            "chunks": [f"{SR}/chunks/robustness/N{N}/R{number_label(R)}.h5" for R in ROBUST_R]}


def map_resolution(label):
    """The resolution checkpoint output of a map (an input function: waits for it)."""
    return lambda w: checkpoints.study_map_resolution.get(system=label, R=MAP_R).output[0]


def caption_N(wildcards, input):
    """N of the study (for the report caption), read from its resolution artefact.

    Before the checkpoint has run its output is only a placeholder input; once it has, the
    job is rebuilt with the real value, which is what runs and what the report shows.
    """
    if "resolution" not in input.keys():
        return "per R"
    return resolution_N(input.resolution) if os.path.exists(input.resolution) else "pending"


# figure -> (file stem, artefacts drawn, resolution checkpoint output or None)
STUDY_FIGURES = {
    "study_growth_map": ("growth_map", {"map": f"{SR}/growth_map.h5"}, map_resolution("ol")),
    "study_control_map": ("control_map", {"map": f"{SR}/control_map.h5"},
                          map_resolution(LQR_MAP)),
    "study_scaling": ("reynolds_scaling", {"scaling": f"{SR}/reynolds_scaling.h5"}, None),
    "study_robustness": ("robustness", {"robustness": f"{SR}/robustness.h5"},
                         lambda w: checkpoints.robustness_resolution.get().output[0]),
}


def studies_targets():
    stems = ["growth_map", "control_map", "reynolds_scaling", "robustness"]
    return [f"{SR}/{stem}.{ext}" for stem in stems for ext in ("h5", "csv", "png", "pdf")]


rule studies:
    input:
        studies_targets(),


checkpoint study_map_resolution:
    output:
        output=f"{SR}/resolution/{{system}}_map_R{{R}}.h5",
    params:
        stage="study_stages.map_resolution_stage",
        system=lambda w: system_and_r(w.system)[0],
        r=lambda w: system_and_r(w.system)[1],
        reynolds=lambda w: float(w.R),
        probes=[list(p) for p in probe_points(MAP_ALPHAS, MAP_BETAS, [PAPER_POINT])],
        candidates=CANDIDATES,
        tolerance=TOLERANCE,
    resources:
        runtime=30,
        mem_mb=1000,
    log:
        f"{RESULTS}/logs/studies/resolution_{{system}}_map_R{{R}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/resolution_{{system}}_map_R{{R}}.tsv",
    script:
        "../scripts/stage.py"


rule growth_map_chunk:
    output:
        output=f"{SR}/chunks/ol_map/R{{R}}/N{{N}}/beta{{axis}}/alpha{{alpha}}.h5",
    params:
        stage="study_stages.map_chunk_stage",
        system="ol",
        reynolds=lambda w: float(w.R),
        N=lambda w: int(w.N),
        alpha=lambda w: float(w.alpha),
        beta=lambda w: w.axis,
    resources:
        runtime=30,
        mem_mb=1000,
    log:
        f"{RESULTS}/logs/studies/ol_map/R{{R}}_N{{N}}_beta{{axis}}_alpha{{alpha}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/ol_map/R{{R}}_N{{N}}_beta{{axis}}_alpha{{alpha}}.tsv",
    script:
        "../scripts/stage.py"


rule control_map_chunk:
    output:
        output=f"{SR}/chunks/lqr_r{{r}}_map/R{{R}}/N{{N}}/beta{{axis}}/alpha{{alpha}}.h5",
    wildcard_constraints:
        r=r"[0-9.e+-]+",
    params:
        stage="study_stages.map_chunk_stage",
        system="lqr",
        r=lambda w: float(w.r),
        reynolds=lambda w: float(w.R),
        N=lambda w: int(w.N),
        alpha=lambda w: float(w.alpha),
        beta=lambda w: w.axis,
    resources:
        runtime=120,
        mem_mb=1000,
    log:
        f"{RESULTS}/logs/studies/lqr_r{{r}}_map/R{{R}}_N{{N}}_beta{{axis}}_alpha{{alpha}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/lqr_r{{r}}_map/R{{R}}_N{{N}}_beta{{axis}}_alpha{{alpha}}.tsv",
    script:
        "../scripts/stage.py"


rule growth_map:
    input:
        resolution=f"{SR}/resolution/ol_map_R{MAP_R}.h5",
        chunks=map_chunks("ol"),
    output:
        output=f"{SR}/growth_map.h5",
        csv=report(f"{SR}/growth_map.csv", caption="../report/study_table.rst",
                   category="Studies"),
    params:
        stage="study_stages.map_merge_stage",
        system="ol",
        reynolds=MAPS["reynolds"],
        alphas=list(map(float, MAP_ALPHAS)),
        betas=list(map(float, MAP_BETAS)),
        paper_point=list(PAPER_POINT),
    log:
        f"{RESULTS}/logs/studies/growth_map.log",
    script:
        "../scripts/stage.py"


rule control_map:
    input:
        resolution=f"{SR}/resolution/{LQR_MAP}_map_R{MAP_R}.h5",
        chunks=map_chunks(LQR_MAP),
        open_loop=f"{SR}/growth_map.h5",
    output:
        output=f"{SR}/control_map.h5",
        csv=report(f"{SR}/control_map.csv", caption="../report/study_table.rst",
                   category="Studies"),
    params:
        stage="study_stages.map_merge_stage",
        system="lqr",
        r=MAPS["r"],
        reynolds=MAPS["reynolds"],
        alphas=list(map(float, MAP_ALPHAS)),
        betas=list(map(float, MAP_BETAS)),
        paper_point=list(PAPER_POINT),
    log:
        f"{RESULTS}/logs/studies/control_map.log",
    script:
        "../scripts/stage.py"


rule scaling_chunk:
    output:
        output=f"{SR}/chunks/scaling/{{system}}/R{{R}}/alpha{{alpha_axis}}_beta{{axis}}.h5",
    wildcard_constraints:
        alpha_axis=r"[0-9.e+-]+x\d+",
    params:
        stage="study_stages.scaling_chunk_stage",
        system=lambda w: system_and_r(w.system)[0],
        r=lambda w: system_and_r(w.system)[1],
        reynolds=lambda w: float(w.R),
        alpha=lambda w: w.alpha_axis,
        beta=lambda w: w.axis,
        candidates=CANDIDATES,
        tolerance=TOLERANCE,
    resources:
        runtime=120,
        mem_mb=1000,
    log:
        f"{RESULTS}/logs/studies/scaling/{{system}}_R{{R}}_alpha{{alpha_axis}}_beta{{axis}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/scaling/{{system}}_R{{R}}_alpha{{alpha_axis}}_beta{{axis}}.tsv",
    script:
        "../scripts/stage.py"


rule reynolds_scaling:
    input:
        **{system.split("_")[0]: [
            f"{SR}/chunks/scaling/{system}/R{number_label(R)}/alpha{label_of(SCALING['alpha'])}"
            f"_beta{label_of(SCALING['beta'])}.h5" for R in reynolds]
           for system, reynolds in SCALING_SYSTEMS.items()},
    output:
        output=f"{SR}/reynolds_scaling.h5",
        csv=report(f"{SR}/reynolds_scaling.csv", caption="../report/study_table.rst",
                   category="Studies"),
    params:
        stage="study_stages.scaling_merge_stage",
        r=SCALING["r"],
        fit_reynolds=SCALING["reynolds"],
    log:
        f"{RESULTS}/logs/studies/reynolds_scaling.log",
    script:
        "../scripts/stage.py"


checkpoint robustness_resolution:
    output:
        output=f"{SR}/resolution/robustness.h5",
    params:
        stage="study_stages.robustness_resolution_stage",
        design=DESIGN,
        probes=sorted({min(ROBUST_R), float(ROBUST["design_reynolds"]), max(ROBUST_R)}),
        candidates=CANDIDATES,
        tolerance=TOLERANCE,
        dt=ROBUST["dt"],
        t_end=ROBUST["t_end"],
        sensors=ROBUST["sensors"],
    resources:
        runtime=60,
        mem_mb=2000,
    log:
        f"{RESULTS}/logs/studies/resolution_robustness.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/resolution_robustness.tsv",
    script:
        "../scripts/stage.py"


rule robustness_design:
    output:
        output=f"{SR}/chunks/robustness/design_N{{N}}.h5",
    params:
        stage="study_stages.robustness_design_stage",
        design=DESIGN,
        N=lambda w: int(w.N),
    resources:
        runtime=30,
        mem_mb=2000,
    log:
        f"{RESULTS}/logs/studies/robustness/design_N{{N}}.log",
    script:
        "../scripts/stage.py"


rule robustness_chunk:
    input:
        design=f"{SR}/chunks/robustness/design_N{{N}}.h5",
    output:
        output=f"{SR}/chunks/robustness/N{{N}}/R{{R}}.h5",
    params:
        stage="study_stages.robustness_chunk_stage",
        reynolds=lambda w: float(w.R),
        dt=ROBUST["dt"],
        t_end=ROBUST["t_end"],
        sensors=ROBUST["sensors"],
    resources:
        runtime=30,
        mem_mb=2000,
    log:
        f"{RESULTS}/logs/studies/robustness/N{{N}}_R{{R}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/robustness/N{{N}}_R{{R}}.tsv",
    script:
        "../scripts/stage.py"


rule robustness:
    input:
        unpack(robustness_chunks),
        resolution=f"{SR}/resolution/robustness.h5",
    output:
        output=f"{SR}/robustness.h5",
        csv=report(f"{SR}/robustness.csv", caption="../report/study_table.rst",
                   category="Studies"),
    params:
        stage="study_stages.robustness_merge_stage",
        sensors=ROBUST["sensors"],
    log:
        f"{RESULTS}/logs/studies/robustness.log",
    script:
        "../scripts/stage.py"


for _name, (_stem, _inputs, _resolution) in STUDY_FIGURES.items():

    rule:
        name:
            _name
        input:
            **_inputs,
            **({"resolution": _resolution} if _resolution else {}),
        output:
            output_png=report(
                f"{SR}/{_stem}.png", caption=f"../report/{_name}.rst", category="Studies"
            ),
            output_pdf=f"{SR}/{_stem}.pdf",
        params:
            stage="study_stages.study_figure_stage",
            figure=_name,
            N=caption_N,
        log:
            f"{RESULTS}/logs/studies/{_name}.log",
        script:
            "../scripts/stage.py"
