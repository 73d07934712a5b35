"""Fixtures that several test modules share."""

import os
import sys
import warnings

# One BLAS thread, as make test sets (OPENBLAS_NUM_THREADS=1), unless the run says otherwise (make
# portability's two): a plain `pytest` would otherwise run OpenBLAS on every core, and the bitwise
# comparisons with Dask workers (one thread each, as Dask's nanny gives them) and the committed digits
# were made on one. It must be set before numpy loads OpenBLAS.
if "numpy" not in sys.modules:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402


@pytest.fixture(scope="module")
def inprocess_client():
    """A Dask client of two single-threaded in-process workers (no network: no dashboard)."""
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "no IP address for 8.8.8.8" without a network
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                      dashboard_address=None) as cluster, distributed.Client(cluster) as client:
            yield client
