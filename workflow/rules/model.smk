# Discretisation sweep -> Chebyshev state-space model per N (paper section 3).


rule model:
    output:
        output=f"{RESULTS}/models/N{{N}}.h5",
    wildcard_constraints:
        N=r"\d+",
    params:
        stage="model_stage",
        alpha=CASE["alpha"],
        beta=CASE["beta"],
        reynolds=CASE["reynolds"],
        outputs=config["outputs"],
        shear_stress=config["shear_stress"],
        N=lambda wc: int(wc.N),
    threads: config["threads"]
    resources:
        runtime=5,
        mem_mb=1000,
    log:
        f"{RESULTS}/logs/model_N{{N}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/model_N{{N}}.tsv",
    script:
        "../scripts/stage.py"
