# Software environment of every rule for `snakemake --software-deployment-method conda`
# (clusters); a plain `snakemake` ignores it and uses the installed package.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ..
