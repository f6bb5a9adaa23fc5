"""Replication package of five neuroevolution studies (see README.md).

Importing it, as both entry points do (``python -m replication`` and the ``replication``
console script), first sets single-threaded numerics: BLAS thread pools can change the order
of floating-point sums, and so the bytes of a result, with the number of cores (parallelism
comes from Snakemake running trials as separate jobs). A value the user set is kept. Then it
fixes numpy's SIMD dispatch, OpenBLAS's kernel and numba's target CPU at one level
(``replication.numeric``), before anything loads them (the command line says in one line if
numpy was loaded first with another choice: ``numeric.check``). Then it registers the tasks'
gymnasium envs (``replication.tasks.ENVS``) by string entry point, which imports no task code.
"""

import os

THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
for _var in THREAD_VARIABLES:
    os.environ.setdefault(_var, "1")

from replication import numeric  # noqa: E402  (imports no numpy)

numeric.apply()

from replication.tasks import register_envs  # noqa: E402  (after the thread and numeric settings)

__version__ = "0.1.0"

register_envs()
