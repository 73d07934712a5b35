"""Exact first-order sensitivities of the flutter onset: the facade of :mod:`flutterlab.flutter.sensitivity`.

The implementation lives with the solvers whose problems it differentiates
(``flutterlab/flutter/sensitivity.py``); this module keeps the old import path
(``from flutterlab.sensitivity import sensitivity, plot_sensitivity, ...``) and, called,
is its function: ``flutterlab.sensitivity(result, kinds)``.
"""

from __future__ import annotations

import sys
import types

from .flutter.sensitivity import (EIGHT_DERIVATIVES, NEGLECTED_BY_EIGHT, PARAMETER_KINDS, dropping,
                                  first_order_drop, leading, left_eigenvector, onset_gradients, plot_sensitivity,
                                  sensitivity, width_exponents)

__all__ = ["sensitivity", "plot_sensitivity", "left_eigenvector", "onset_gradients", "width_exponents",
           "PARAMETER_KINDS", "EIGHT_DERIVATIVES", "NEGLECTED_BY_EIGHT", "leading", "first_order_drop",
           "dropping"]


class _CallableModule(types.ModuleType):
    """``flutterlab.sensitivity`` is this module and, called, its function :func:`sensitivity`:
    the package exports the name ``sensitivity``, and importing the submodule rebinds that name
    to the module, so both must behave alike whichever is imported first."""

    def __call__(self, result, kinds=PARAMETER_KINDS):
        return sensitivity(result, kinds)


sys.modules[__name__].__class__ = _CallableModule
