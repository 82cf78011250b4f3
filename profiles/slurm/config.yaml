# Snakemake 9 profile: every job is submitted to SLURM (snakemake-executor-plugin-slurm 2.8).
#   .venv/bin/snakemake --profile profiles/slurm [--configfile config/quick.yaml] [targets]
# Run it from the repository root on a login node; the compute nodes must see this checkout
# and its .venv on a shared file system (each job runs `.venv/bin/python -m snakemake`).
executor: slurm
jobs: 100               # jobs queued or running at once (the paper's DAG has ~140)
latency-wait: 60        # seconds to wait for a job's outputs to show up on the shared FS
retries: 1              # one resubmission; the rules' requests double for it
rerun-incomplete: true
keep-going: true
printshellcmds: true
# With a cluster executor `cores` does not limit the workflow (`jobs` does), only the group
# jobs below: their members run at most 4 at a time, so one group asks for <= 4 CPUs.
# Must not exceed the CPUs of one node, or the group job stays PENDING for ever.
cores: 4

# Job status without accounting. The plugin defaults to `sacct` whenever the binary exists;
# without slurmdbd (AccountingStorageType=accounting_storage/none) every sacct poll fails,
# so Snakemake never learns that a job has finished and waits for ever. `squeue` asks
# slurmctld, which remembers finished jobs for MinJobAge seconds (default 300). The plugin
# still falls back to sacct if MinJobAge < 3 x slurm-init-seconds-before-status-checks
# (default 40 s, so MinJobAge >= 120 s is needed). With working accounting sacct is the
# better choice: then set this to sacct or delete the line.
slurm-status-command: squeue
slurm-status-attempts: 5
# Job logs: .snakemake/slurm_logs/rule_<rule>/<wildcards>/<jobid>.log. The plugin deletes
# the logs of successful jobs; set this to true to keep them.
slurm-keep-successful-logs: false
# slurm-no-account: true   # cluster without accounts: skip the plugin's (sacct) guess
# slurm-qos: normal

# Resources are requested in one place, the rules (workflow/rules/*.smk: runtime in minutes
# and mem_mb, doubled on the retry above; CPUs = the rule's threads). These defaults apply only
# to rules that request nothing (figures and tables, seconds each). Partition and account:
# unset = the cluster's default partition and the plugin's guess of your account; to choose,
# uncomment (they apply to every job).
default-resources:
  runtime: 5            # minutes
  mem_mb: 1000
  # slurm_partition: "compute"
  # slurm_account: "myproject"

# Figures and tables take seconds each: rather than one SLURM job per figure, they go into two
# group jobs, report_linear and report_cfd.  The groups are declared once, in the rules
# (`group:` in figures.smk, tables.smk, cfd.smk; ignored when running locally).  A group job
# is submitted once all its inputs exist.  Its request: members 4 at a time (`cores`), CPUs
# and mem_mb summed over one layer, runtime summed over the layers.
group-components:       # up to this many independent pieces in one group job
  - report_linear=30
  - report_cfd=10
