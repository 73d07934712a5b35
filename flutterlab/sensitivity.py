"""Exact first-order sensitivities of the flutter onset: the facade of :mod:`flutterlab.flutter.sensitivity`.

The implementation lives with the solvers whose problems it differentiates
(``flutterlab/flutter/sensitivity.py``); this module keeps the old import path
(``from flutterlab.sensitivity import sensitivity, plot_sensitivity, ...``) and, called,
is its function: ``flutterlab.sensitivity(result, kinds)``.
"""

from __future__ import annotations

import sys
import types

from .flutter.sensitivity import (EIGHT_DERIVATIVES, NEGLECTED_BY_EIGHT, PARAMETER_KINDS, left_eigenvector,
                                  onset_gradients, plot_sensitivity, sensitivity, width_exponents)

__all__ = ["sensitivity", "plot_sensitivity", "left_eigenvector", "onset_gradients", "width_exponents",
           "PARAMETER_KINDS", "EIGHT_DERIVATIVES", "NEGLECTED_BY_EIGHT", "leading", "first_order_drop",
           "dropping"]


# ----------------------------------------------------------------------------- reading a table

def leading(table, kind="scale", top=4, column="elasticity") -> pd.Series:
    """The ``top`` rows of ``kind`` with the largest ``|column|``, largest first, by name (a Series)."""
    rows = table[table["kind"] == kind].set_index("name" if kind == "scale" else "parameter")[column]
    return rows.reindex(rows.abs().sort_values(ascending=False).index).head(top)


def first_order_drop(table, names=NEGLECTED_BY_EIGHT) -> pd.Series:
    r"""First-order change of :math:`U_f` (m/s) when each derivative of ``names`` alone is dropped:
    its scale factor goes from 1 to 0, :math:`\Delta U_f \approx -\partial U_f/\partial s_i`."""
    scale = table[table["kind"] == "scale"].set_index("name")["dU_dp"]
    return -scale.reindex(list(names))


def dropping(analysis, derivatives, table, names=NEGLECTED_BY_EIGHT) -> dict:
    r"""The exact and the first-order effect on the onset of dropping the derivatives ``names``.

    ``analysis`` re-runs the analysis of ``table`` with other derivatives (a
    :class:`flutterlab.uncertainty.FlutterAnalysis`); it is re-run with ``names`` set to zero.  The
    prediction is :math:`\Delta U_f \approx -\sum_{i} \partial U_f/\partial s_i` (the scale rows of
    ``table``).  Returns ``U``, ``U_dropped`` (NaN when it no longer flutters in the range searched),
    ``change``, ``first_order`` (m/s), ``change_percent`` and the re-run's ``message``.
    """
    rerun = analysis(derivatives.scaled({name: 0.0 for name in names}))
    U = float(table.attrs["U"])
    dropped = np.nan if rerun.critical is None else float(rerun.critical.U)
    return {"U": U, "U_dropped": dropped, "change": dropped - U,
            "first_order": float(first_order_drop(table, names).sum()),
            "change_percent": 100 * (dropped / U - 1), "message": rerun.message}


class _CallableModule(types.ModuleType):
    """``flutterlab.sensitivity`` is this module and, called, its function :func:`sensitivity`:
    the package exports the name ``sensitivity``, and importing the submodule rebinds that name
    to the module, so both must behave alike whichever is imported first."""

    def __call__(self, result, kinds=PARAMETER_KINDS):
        return sensitivity(result, kinds)


sys.modules[__name__].__class__ = _CallableModule
