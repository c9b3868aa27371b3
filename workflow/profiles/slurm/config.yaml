# snakemake --profile workflow/profiles/slurm: every reconstruction a Slurm job (Snakemake 7's
# own --slurm executor: sbatch to submit, sacct or scontrol to follow). On a real cluster,
# change slurm_partition (and add slurm_account=<account> where the site wants one), and the
# per-job resources to what the scans need: a 24-view scan: about 15 s and 0.6 GB at its peak on two cores.
slurm: true
jobs: 50
keep-going: true
rerun-incomplete: true
printshellcmds: true
latency-wait: 30
# One sacct (or scontrol) call per second at most. Without it, Snakemake 7.21 checks a job every
# ~33 s (0.03 per second), which adds half a minute to a 15-second scan.
max-status-checks-per-second: 1
default-resources:
  - slurm_partition=debug
  - mem_mb=2000
  - runtime=30
