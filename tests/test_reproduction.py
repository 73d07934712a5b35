"""Every reproduced number is within its stated tolerance of the paper, from results/*.csv.

The notebooks write the tables (``flutterlab.report``); ``make test`` runs this file after
nbval has executed them.  Run on its own without results it skips, unless
``FLUTTERLAB_REQUIRE_RESULTS=1`` (as ``make test`` sets), when missing tables fail.
"""

import os

import numpy as np
import pandas as pd
import pytest

from flutterlab import examples, report

#: The tables the notebooks reproduce: every table of data/paper/ but those that cannot be
#: (Table 9: the asymmetric bridge's model is not published).
EXPECTED_TABLES = examples.expected_tables()
#: Percentage points: ten significant digits of two numbers near 100 recompute their difference to
#: about 2e-7 points; 1e-5 is far below any printed difference (0.01 points) and above that.
RECOMPUTED_DIFFERENCE = 1e-5


def _load(name):
    path = report.RESULTS / f"{name}.csv"
    if not path.is_file():
        if os.environ.get("FLUTTERLAB_REQUIRE_RESULTS") == "1":
            pytest.fail(f"{path} is missing: the notebook that writes it did not run or did not write it")
        pytest.skip(f"{path} not written yet (run the notebooks first)")
    return pd.read_csv(path, keep_default_na=False)


@pytest.mark.parametrize("name", EXPECTED_TABLES)
def test_every_number_is_within_its_tolerance(name):
    frame = _load(name)
    assert list(frame.columns) == report.COLUMNS
    assert len(frame) > 0
    recomputed = 100 * (frame["this_work"] - frame["paper"]) / frame["paper"]
    # the written difference is the one its two numbers make: the CSV holds 10 significant digits,
    # so a difference recomputed from them is good to about 1e-7 percentage points, whatever its
    # size (a relative test fails on a difference near zero: issue 19)
    np.testing.assert_allclose(recomputed, frame["difference_percent"], rtol=0, atol=RECOMPUTED_DIFFERENCE)
    outside = frame[recomputed.abs() > frame["tolerance_percent"]]
    assert outside.empty, f"{name}: beyond tolerance:\n{outside.to_string()}"


@pytest.mark.parametrize("name", EXPECTED_TABLES)
def test_every_difference_above_one_percent_is_explained(name):
    frame = _load(name)
    unexplained = frame[(frame["difference_percent"].abs() > report.EXPLAIN_ABOVE_PERCENT)
                        & (frame["note"].str.strip() == "")]
    assert unexplained.empty, f"{name}: unexplained differences:\n{unexplained.to_string()}"
