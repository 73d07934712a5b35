"""Wind inputs of the buffeting analysis: static force coefficients, turbulence, aerodynamic admittance.

* :mod:`.coefficients` -- :class:`StaticCoefficients` (wind-tunnel convention, mapped to Eq. (1)'s axes
  by :mod:`flutterlab.conventions`), from numbers or from a table against incidence;
* :mod:`.turbulence` -- :class:`Turbulence`: one-sided von Karman or Kaimal spectra, Davenport's
  exponential coherence;
* :mod:`.io` -- :func:`read_wind`: the wind file (JSON: turbulence, coefficients or a coefficient table, admittance);
* :mod:`.admittance` -- the aerodynamic admittance ("unity", "davenport", "sears" or a callable of
  ``f_hat = f B / U``), which multiplies the force **amplitude** (the load PSD by its square modulus).
"""

from .admittance import ADMITTANCES, admittance_function
from .coefficients import StaticCoefficients
from .io import Wind, read_wind
from .turbulence import SPECTRA, Turbulence

__all__ = ["StaticCoefficients", "Turbulence", "Wind", "read_wind", "admittance_function", "ADMITTANCES", "SPECTRA"]
