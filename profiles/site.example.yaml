# A site's Slurm settings, for `snakemake --workflow-profile profiles/slurm --configfile
# site.yaml --config scale=paper`: copy this file to site.yaml (or anywhere) and fill in what
# your cluster needs. An empty value passes nothing, so the cluster's default applies. They are
# added to every Slurm job's size (profiles/slurm/resources.yaml); none of them replaces it.
slurm_partition: ""     # sbatch -p
slurm_account: ""       # sbatch -A (the plugin guesses one, with a warning, when none is given)
slurm_qos: ""           # sbatch --qos
slurm_runtime_max: 0    # minutes; 0: none. Caps every Slurm job's runtime to fit a partition's
                        # limit (a group job's members share it: each gets max / members)
