"""Three-dimensional finite-element model of a bridge and its natural modes.

A :class:`Model` is plain data (nodes, space beams with their :class:`Section` and
:class:`Deck`, catenary cables, rigid links, masses, supports); functions act on it:

* :func:`read_model`, :func:`write_model` -- the JSON file (:mod:`.io`, schema in data/README.md);
* :func:`assemble` -- the validated sparse system, an :class:`~.assembly.Assembly` (:mod:`.assembly`);
* :func:`modal` -- ARPACK shift-invert natural modes as :class:`flutterlab.modes.Modes` (:mod:`.modal`).

The cable element is :mod:`.cable`.  ``Model.from_json``, ``model.to_json`` and
``model.assemble()`` of flutterlab 0.1 still work in 0.2, with a deprecation warning.
"""

import warnings

from ..errors import FlutterlabDeprecationWarning
from .assembly import Assembly, assemble
from .cable import (CableConvergenceError, CableTensions, CatenaryCable, SlackCableError,
                    catenary_cable_matrices, ernst_modulus)
from .io import read_model, write_model
from .modal import modal, natural_modes
from .model import Deck, Model, Section

__all__ = ["Assembly", "CableConvergenceError", "CableTensions", "CatenaryCable", "Deck", "Model",
           "Section", "SlackCableError", "assemble", "catenary_cable_matrices", "ernst_modulus", "modal",
           "natural_modes", "read_model", "write_model"]


# -- the methods of 0.1, for one release (defined here, where model, assembly and io meet) --
def _deprecated(old: str, new: str):
    warnings.warn(f"{old} is deprecated: use {new} (flutterlab 0.3 removes it)", FlutterlabDeprecationWarning,
                  stacklevel=3)


def _from_json(cls, path):
    _deprecated("Model.from_json(path)", "flutterlab.fem.read_model(path)")
    return read_model(path)


def _to_json(self, path):
    _deprecated("model.to_json(path)", "flutterlab.fem.write_model(model, path)")
    write_model(self, path)


def _assemble(self):
    _deprecated("model.assemble()", "flutterlab.fem.assemble(model)")
    return assemble(self)


Model.from_json = classmethod(_from_json)
Model.to_json = _to_json
Model.assemble = _assemble
