"""flutterlab: coupled flutter analysis of long-span bridges with 18 flutter derivatives.

Layers, from the derivation to the user:
``symbolic`` (SymPy derivation) -> ``_generated`` (emitted numpy code) ->
``derivatives``, ``fem``, ``modes``, ``flutter``, ``classical`` -> notebooks -> book.

Names are imported lazily, so ``import flutterlab`` stays cheap and each layer
can be used on its own.
"""

from importlib import import_module

from . import _moved

_moved.install()

__version__ = "0.1.0"

_PUBLIC = {
    "FlutterDerivatives": "flutterlab.derivatives",
    "Model": "flutterlab.fem",
    "Section": "flutterlab.fem",
    "Deck": "flutterlab.fem",
    "modal": "flutterlab.fem",
    "read_model": "flutterlab.fem",
    "write_model": "flutterlab.fem",
    "assemble": "flutterlab.fem",
    "Modes": "flutterlab.modes",
    "multimode": "flutterlab.flutter",
    "direct": "flutterlab.flutter",
    "FlutterResult": "flutterlab.flutter",
    "in_wind": "flutterlab.flutter",
    "in_wind_direct": "flutterlab.flutter",
    "plot_in_wind": "flutterlab.flutter",
    "FlutterlabError": "flutterlab.errors",
    "DERIVATIVE_NAMES": "flutterlab.conventions",
    "plot_sensitivity": "flutterlab.sensitivity",
    "FlutterAnalysis": "flutterlab.uncertainty",
    "monte_carlo": "flutterlab.uncertainty",
    "first_order_std": "flutterlab.uncertainty",
    "point_std": "flutterlab.uncertainty",
    "read_csv_with_std": "flutterlab.uncertainty",
    "map_analyses": "flutterlab.uncertainty",
    "study": "flutterlab.uncertainty",
    "StaticCoefficients": "flutterlab.wind",
    "Turbulence": "flutterlab.wind",
}
#: Names that are modules: ``flutterlab.sensitivity`` is the module, callable as its function
#: ``sensitivity(result)`` (so the name means the same whether the submodule was imported first).
_MODULES = {"sensitivity": "flutterlab.sensitivity", "buffeting": "flutterlab.buffeting"}

__all__ = sorted(set(_PUBLIC) | set(_MODULES))


def __getattr__(name):
    if name in _MODULES:
        return import_module(_MODULES[name])
    try:
        module = _PUBLIC[name]
    except KeyError:
        raise AttributeError(f"module 'flutterlab' has no attribute {name!r}") from None
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_PUBLIC) | set(_MODULES))
