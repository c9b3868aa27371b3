# snakemake --profile workflow/profiles/local: this machine's cores, one bad scan does not
# stop the others, a job interrupted half-way is redone.
cores: 2
keep-going: true
rerun-incomplete: true
printshellcmds: true
