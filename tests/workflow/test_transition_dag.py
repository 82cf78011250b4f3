"""The transition DAG of the cluster overlay, planned (a dry run; no DNS needed): one gain job
per controlled wave up to the cut-off, and every search at both resolutions."""

import subprocess

from ..test_workflow import SNAKEMAKE, copy_workflow, planned_rules


def test_the_cluster_overlay_plans_a_gain_job_per_wave_and_every_search(tmp_path):
    work = copy_workflow(tmp_path)
    result = subprocess.run(
        [str(SNAKEMAKE), "transition", "-n", "--cores", "2", "--configfile",
         "config/config.yaml", "config/transition-cluster.yaml"],
        cwd=work, capture_output=True, text=True, timeout=300)
    planned = planned_rules(result)
    # cut-off (2, 2): (0, 1), (0, 2) and (i, j) for i = 1, 2, |j| <= 2, i.e. 12 waves per
    # case; 4 designed controllers x 2 disturbances; 5 controllers x 2 disturbances x 2 grids
    assert planned["transition_gain"] == 12 * 4 * 2
    assert planned["transition_threshold"] == 5 * 2 * 2
    assert "gains/min_growth_of_oblique_2_-2.h5" in result.stdout + result.stderr
