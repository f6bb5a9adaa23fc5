"""``python -m replication``: single-threaded numerics first, then the command line.

BLAS thread pools can change the order of floating-point sums, and so the bytes of a result,
with the number of cores; every trial therefore runs its linear algebra on one thread (parallelism
comes from Snakemake running trials as separate jobs).
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from replication.cli import main  # noqa: E402

raise SystemExit(main())
