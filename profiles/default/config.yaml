# The local defaults.  Snakemake 9 reads profiles/default/ (beside the Snakefile) without
# a flag; `--workflow-profile none` ignores it, options on the command line override it.
cores: 2
# After a hard kill (SIGKILL, a lost node): `snakemake --unlock`, then the same command.
# Files that a killed job was writing are marked incomplete and made again.
rerun-incomplete: true
printshellcmds: true
