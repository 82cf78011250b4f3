# Transition thresholds of the controlled flow (docs/transition.md), `make transition`: a
# bisection on the initial energy E0 per (controller, disturbance), one 3-D DNS (Dedalus,
# `make install-dns`) per E0.  Not part of `all`: machines without Dedalus run `make paper`.
include: "transition_common.smk"


rule transition:
    input:
        f"{TR}/thresholds.csv",
        f"{TR}/thresholds.md",
        f"{TR}/energy_histories.png",
        f"{TR}/thresholds.png",


rule transition_threshold:
    input:
        unpack(transition_start),
    output:
        output=f"{TR}/{{controller}}_{{disturbance}}_{{resolution}}.h5",
    log:
        f"{RESULTS}/logs/studies/transition/{{controller}}_{{disturbance}}_{{resolution}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/transition/{{controller}}_{{disturbance}}_{{resolution}}.tsv"
    wildcard_constraints:
        controller="|".join(TR_CONTROLLERS),
        disturbance="|".join(TR_DISTURBANCES),
        resolution="base|fine",
    threads: TRANSITION["ranks"]  # one core per MPI rank
    resources:
        mpi=TRANSITION["ranks"],
        runtime=TRANSITION["runtime"],  # minutes, the whole bisection
        mem_mb=2000,
    params:
        **stage("transition.threshold_stage"),
        record=lambda w: (
            f"{TR}/records/{w.controller}_{w.disturbance}_{w.resolution}{CHECKPOINT_SUFFIX}"
        ),
        controller=lambda w: w.controller,
        disturbance=lambda w: w.disturbance,
        reynolds=TRANSITION["reynolds"],
        resolution=lambda w: w.resolution,
        start_margin=transition_margin,
        box=lambda w: transition_box(w.disturbance, w.resolution),
        dt=lambda w: transition_dt(w.resolution),
        horizon=TRANSITION["horizon"],
        sample_every=TRANSITION["sample_every"],
        N=TRANSITION["N"],
        discretisation=config["discretisation"],
        r=TRANSITION["r"],
        noise_fraction=lambda w: TRANSITION["disturbances"][w.disturbance].get(
            "noise_fraction", 0.0
        ),
        seed=lambda w: TRANSITION["disturbances"][w.disturbance].get("seed", 0),
        s=config["lqe"]["s"],
        process_noise=config["lqe"]["process_noise"],
        outputs=config["outputs"],
        shear_stress=config["shear_stress"],
        control_cutoff=TRANSITION.get("control_cutoff"),
        min_growth=TR_MIN_GROWTH,
        criterion=TRANSITION["criterion"],
        bracket=TRANSITION["bracket"],
        ranks=TRANSITION["ranks"],
    script:
        "../scripts/stage.py"


rule transition_gain:
    output:
        output=f"{TR}/gains/{{controller}}_{{disturbance}}_{{i}}_{{j}}.h5",
    log:
        f"{RESULTS}/logs/studies/transition/gain_{{controller}}_{{disturbance}}_{{i}}_{{j}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/transition/gain_{{controller}}_{{disturbance}}_{{i}}_{{j}}.tsv"
    wildcard_constraints:
        controller="|".join(c for c in TR_CONTROLLERS if c != "ol"),
        disturbance="|".join(TR_DISTURBANCES),
        i=r"\d+",
        j=r"-?\d+",
    threads: 1
    resources:
        runtime=30,  # minutes; seconds for LQ gains, up to minutes for min-growth
        mem_mb=2000,
    params:
        **stage("transition.gain_stage"),
        controller=lambda w: w.controller,
        reynolds=TRANSITION["reynolds"],
        box=lambda w: {k: transition_box(w.disturbance)[k] for k in ("Lx", "Lz")},
        i=lambda w: int(w.i),
        j=lambda w: int(w.j),
        N=TRANSITION["N"],
        discretisation=config["discretisation"],
        r=TRANSITION["r"],
        s=config["lqe"]["s"],
        process_noise=config["lqe"]["process_noise"],
        outputs=config["outputs"],
        shear_stress=config["shear_stress"],
        min_growth=TR_MIN_GROWTH,
    script:
        "../scripts/stage.py"


rule transition_thresholds:
    input:
        inputs=transition_searches(),
    output:
        csv_path=f"{TR}/thresholds.csv",
        md_path=f"{TR}/thresholds.md",
    log:
        f"{RESULTS}/logs/studies/transition/thresholds.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/transition/thresholds.tsv"
    params:
        **stage("transition.thresholds_table_stage"),
    script:
        "../scripts/stage.py"


rule transition_figures:
    input:
        searches=[f"{TR}/{c}_{d}_base.h5" for c in TR_CONTROLLERS for d in TR_DISTURBANCES],
        thresholds=f"{TR}/thresholds.csv",
    output:
        f"{TR}/energy_histories.png",
        f"{TR}/energy_histories.pdf",
        f"{TR}/thresholds.png",
        f"{TR}/thresholds.pdf",
    log:
        f"{RESULTS}/logs/studies/transition/figures.log",
    benchmark:
        f"{RESULTS}/benchmarks/studies/transition/figures.tsv"
    params:
        **stage("transition.transition_figures_stage"),
        energy_stem=lambda w, output: output[0].removesuffix(".png"),
        bars_stem=lambda w, output: output[2].removesuffix(".png"),
    script:
        "../scripts/stage.py"
