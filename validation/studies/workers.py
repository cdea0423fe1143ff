"""Worker processes for trials run side by side (the sweep, the demo, tuning).

A worker is one core's worth of work: its BLAS runs on one thread. With OpenBLAS's
default of one thread per core, the idle threads of two workers spin after each matrix
product and take the cores from each other: a 2-worker sweep of 300-s trials on 2 cores
ran 1.5× faster than one worker instead of 2.0× (measured with ``bench_sweep.py``; the
simulation loop itself already runs with one BLAS thread, :mod:`rmp_pin.simulation`).
"""

from __future__ import annotations

# numpy and scipy each bring their own OpenBLAS: both are loaded here, so that the limit
# below finds them (it reaches only the libraries already loaded).
import numpy as np
import scipy.linalg
from threadpoolctl import threadpool_limits


def one_blas_thread() -> None:
    """Limit this process's BLAS to one thread (a ``ProcessPoolExecutor`` initializer).

    numpy and scipy, and with them their BLAS, are imported with this module: a fresh
    ``spawn`` worker may run the initializer before it has imported anything else.
    """
    assert np.__version__ and scipy.linalg.__name__  # the imports above are what matter
    threadpool_limits(limits=1, user_api="blas")


__all__ = ["one_blas_thread"]
