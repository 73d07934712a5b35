"""Buffeting response below flutter: the frequency-domain multimode analysis with the self-excited
forces of all 18 derivatives (:mod:`.analysis`), the mean-wind static response and divergence
(:mod:`.static`), peak factors (:mod:`.peak`), the result (:mod:`.result`) and the design summary
(:mod:`.design`: flutter margin, damping thresholds)."""

from .analysis import buffeting
from .design import DesignSummary, design_settings, design_summary, stable_speeds
from .peak import davenport_peak_factor
from .result import BuffetingResult
from .static import divergence_speed, fe_static_matrices, mean_deck_response, mean_response, section_divergence_speed

__all__ = ["buffeting", "BuffetingResult", "mean_response", "mean_deck_response", "fe_static_matrices", "divergence_speed", "section_divergence_speed",
           "davenport_peak_factor", "design_settings", "design_summary", "DesignSummary", "stable_speeds"]


import sys as _sys
import types as _types


class _CallableModule(_types.ModuleType):
    """``flutterlab.buffeting`` is this package and, called, its function :func:`buffeting`: the
    package exports the name ``buffeting``, and importing the subpackage rebinds that name to the
    package, so both must behave alike whichever is imported first (as ``flutterlab.sensitivity``)."""

    def __call__(self, *args, **kwargs):
        return buffeting(*args, **kwargs)


_sys.modules[__name__].__class__ = _CallableModule
