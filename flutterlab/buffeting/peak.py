r"""Expected extremes: Davenport's peak factor.

For a stationary Gaussian response of standard deviation sigma, spectral moments ``m0``, ``m2`` (one-sided,
Hz) and zero up-crossing rate ``nu = sqrt(m2 / m0)``, the expected largest value over a duration T is
``mean + g sigma`` with (Davenport 1964)

.. math:: g = \sqrt{2 \ln(\nu T)} + \frac{0.5772}{\sqrt{2 \ln(\nu T)}} .

It holds for ``nu T`` well above one; below ``nu T = e`` (too few cycles) ``nu T`` is taken as ``e``.
"""

from __future__ import annotations

import numpy as np

from ..defaults import PEAK_DURATION as DEFAULT_DURATION  # the default duration of the extremes (s): 10 minutes
from ..errors import AnalysisInputError


def checked_duration(duration, where="buffeting peak: duration") -> float:
    """``duration`` in seconds (a number, or text of one), positive and finite; else an AnalysisInputError
    that starts with ``where`` (the argument's name as the caller knows it)."""
    try:
        seconds = float(duration)
    except (TypeError, ValueError):
        seconds = np.nan
    if not (np.isfinite(seconds) and seconds > 0):
        raise AnalysisInputError(f"{where} {duration}: the duration of the expected extremes must be a positive "
                                 f"number of seconds (default {DEFAULT_DURATION:g})")
    return seconds
EULER_GAMMA = 0.5772156649


def davenport_peak_factor(nu, duration=DEFAULT_DURATION):
    """Davenport's peak factor for up-crossing rates ``nu`` (Hz) over ``duration`` (s)."""
    n = np.maximum(np.asarray(nu, dtype=float) * float(duration), np.e)
    root = np.sqrt(2 * np.log(n))
    return root + EULER_GAMMA / root
