"""Flutter derivatives: the 18 functions of the paper's Eq. (1) and everything that makes them.

* :mod:`.core` -- :class:`FlutterDerivatives`: evaluation, interpolation (the paper's step 2),
  extrapolation policy, scaling and re-valuing for studies;
* :mod:`.table` -- reading a measured table (CSV or DataFrame) with its row and column checks;
* :mod:`.closed_forms` -- Theodorsen's thin airfoil and the quasi-steady derivatives;
* :mod:`.notations` -- converters from Zasso's and Starossek's notations (Eqs. 2-3);
* :mod:`.plot` -- the derivatives against Ured.
"""

from .core import FlutterDerivatives

__all__ = ["FlutterDerivatives"]
