# Picked up by a plain `snakemake` in the repository root.
cores: all
keep-going: false
rerun-incomplete: true
printshellcmds: false
rerun-triggers: [mtime, params, input, code]
