# Non-linear finite-volume Navier-Stokes runs (section 6.7), Table 3, figures 16-19.

CFD = config["cfd"]
CFD_RUNS = [(system, m) for system, multiples in CFD["runs"].items() for m in multiples]


CFD_RUN_PARAMS = dict(
    stage="cfd_stage",
    dt=CFD["dt"],
    t_end=CFD["t_end"],
    sample_every=CFD["sample_every"],
    checkpoint_every=CFD["checkpoint_every"],
    blowup_energy=CFD["blowup_energy"],
)


rule cfd_run:
    input:
        unpack(lambda wc: cfd_inputs(wc.system)),
    output:
        output=f"{RESULTS}/cfd/{{system}}_m{{m}}.h5",
    params:
        **CFD_RUN_PARAMS,
        system=lambda wc: wc.system,
        multiple=lambda wc: int(wc.m),
        grid=CFD["grid"],
    threads: 1
    resources:
        runtime=scaled(30),  # minutes; ~40 s on the paper's 96 x 32 grid
        mem_mb=scaled(2000),
    log:
        f"{RESULTS}/logs/cfd_{{system}}_m{{m}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/cfd_{{system}}_m{{m}}.tsv",
    script:
        "../scripts/stage.py"


rule cfd_grid_study:
    input:
        **cfd_inputs("ol"),
    output:
        output=f"{RESULTS}/cfd/convergence/grid{{i}}.h5",
    params:
        **(CFD_RUN_PARAMS | {"t_end": CFD["convergence"]["t_end"]}),
        system="ol",
        multiple=CFD["convergence"]["multiple"],
        grid=lambda wc: CFD["convergence"]["grids"][int(wc.i)],
    threads: 1
    resources:
        runtime=scaled(60),  # up to 128 x 48 cells
        mem_mb=scaled(4000),
    log:
        f"{RESULTS}/logs/cfd_grid{{i}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/cfd_grid{{i}}.tsv",
    script:
        "../scripts/stage.py"


rule table3:
    input:
        published=config["published"],
        **{f"{s}_m{m}": f"{RESULTS}/cfd/{s}_m{m}.h5" for s, m in CFD_RUNS},
    output:
        csv_path=report(
            f"{RESULTS}/tables/table3.csv", caption="../report/table.rst", category="Tables"
        ),
        md_path=f"{RESULTS}/tables/table3.md",
    params:
        stage="table3_stage",
        window=CFD["table_window"],
    log:
        f"{RESULTS}/logs/table3.log",
    benchmark:
        f"{RESULTS}/benchmarks/table3.tsv",
    script:
        "../scripts/stage.py"


rule cfd_grid_convergence_table:
    input:
        production=f"{RESULTS}/cfd/ol_m{CFD['convergence']['multiple']}.h5",
        **{f"grid{i}": f"{RESULTS}/cfd/convergence/grid{i}.h5"
           for i in range(len(CFD["convergence"]["grids"]))},
    output:
        csv_path=report(
            f"{RESULTS}/tables/cfd_grid_convergence.csv",
            caption="../report/table.rst",
            category="Tables",
        ),
        md_path=f"{RESULTS}/tables/cfd_grid_convergence.md",
    params:
        stage="grid_convergence_stage",
        window=CFD["table_window"],
    log:
        f"{RESULTS}/logs/cfd_grid_convergence.log",
    benchmark:
        f"{RESULTS}/benchmarks/cfd_grid_convergence.tsv",
    script:
        "../scripts/stage.py"
