"""Fixtures that several test modules share."""

import warnings

import pytest


@pytest.fixture(scope="module")
def inprocess_client():
    """A Dask client of two single-threaded in-process workers (no network: no dashboard)."""
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "no IP address for 8.8.8.8" without a network
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                      dashboard_address=None) as cluster, distributed.Client(cluster) as client:
            yield client
