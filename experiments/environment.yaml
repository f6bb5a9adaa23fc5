# Named by every rule's `conda:` directive for `snakemake --lint`, and what the jobs need: the
# package with the pinned versions. It is not a deployment: every job runs the Python that runs
# snakemake by its absolute path (install once with `pip install -e ".[cluster]" -c
# constraints.txt`, on a filesystem the nodes share), and the workflow refuses
# `--software-deployment-method conda` (replication.snakecheck.check_deployment), which would
# build an environment no job uses. README, "Running the paper scale on a cluster".
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -c ../constraints.txt
      - -e ..
