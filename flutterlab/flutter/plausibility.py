r"""Inputs that are valid numbers but almost surely in the wrong units: warned, with the reason.

A flutter analysis accepts any positive mass, width and frequency, and a unit slip gives a
clean-looking wrong answer: generalized masses in tonnes (1000 times too light) flutter at a
fraction of the speed, a deck width in millimetres puts every K a thousand times off, and
frequencies in Hz read as rad/s are 2 pi too low.  Each check compares a dimensionless group
with the range bridge decks span, and warns (:class:`~flutterlab.errors.FlutterlabWarning`)
naming the quantity, its value and that range:

* the deck width ``B``;
* the mass ratio :math:`\mu = m / (\rho B^2)` and the inertia ratio :math:`\nu = I / (\rho B^4)`
  of the lowest bending and the lowest torsional mode, with the equivalent mass per length of a
  mode :math:`m = M_r / \int (h^2 + p^2)\,ds` and inertia :math:`I = M_r / \int \alpha^2\,ds`
  (exact for a section model);
* the lowest natural frequency (a period of more than 40 s: Hz written as rad/s).

``warnings.simplefilter("error", FlutterlabWarning)`` (the command line's ``--strict``) turns
them into errors.
"""

from __future__ import annotations

import warnings

import numpy as np

from .. import _validate
from ..errors import FlutterlabWarning
from ..modes.quadrature import station_weights

_AIR = _validate.PLAUSIBLE_AIR_DENSITY
#: Deck widths of bridges (m).
PLAUSIBLE_WIDTH = (2.0, 100.0)
#: m / (rho B^2) of bridge decks: about 5 to 100 for steel boxes and concrete decks alike.
PLAUSIBLE_MASS_RATIO = (1.0, 2000.0)
#: I / (rho B^4): about 0.5 to 10.
PLAUSIBLE_INERTIA_RATIO = (0.02, 200.0)
#: The lowest natural frequency of a bridge (rad/s): from a 40 s period (the longest suspension
#: spans' first lateral mode is about 27 s) to 60 rad/s.
PLAUSIBLE_LOWEST_FREQUENCY = (0.15, 60.0)


def _warn(message):
    warnings.warn(message, FlutterlabWarning, stacklevel=4)


def equivalent_section(modes):
    """``(m, I)`` per length (kg/m, kg m^2/m) of the lowest bending and lowest torsional mode, NaN
    where the modes have none: :math:`M_r / \\int (h^2 + p^2) ds` and :math:`M_r / \\int \\alpha^2 ds`."""
    shapes = modes.deck_shapes
    w = station_weights(shapes.s, shapes.deck)
    translation = w @ (shapes.h ** 2 + shapes.p ** 2)
    rotation = w @ shapes.alpha ** 2
    bending = np.flatnonzero(translation * modes.B_ref ** 2 / 4 > rotation)
    torsion = np.flatnonzero(rotation * modes.B_ref ** 2 / 4 >= translation)
    mass = modes.generalized_mass
    m = mass[bending[0]] / translation[bending[0]] if bending.size and translation[bending[0]] > 0 else np.nan
    I = mass[torsion[0]] / rotation[torsion[0]] if torsion.size and rotation[torsion[0]] > 0 else np.nan
    return float(m), float(I), (int(bending[0]) if bending.size else None), (int(torsion[0]) if torsion.size else None)


def check_modes(modes, rho, where: str = "") -> None:
    """Warn about an implausible deck width, mass or inertia ratio or lowest frequency of ``modes``."""
    prefix = f"{where}: " if where else ""
    B = float(modes.B_ref)
    lo, hi = PLAUSIBLE_WIDTH
    if not lo <= B <= hi:
        _warn(f"{prefix}deck width B = {B:g} m is implausible (bridge decks: {lo:g}-{hi:g} m); check the units "
              "(millimetres for metres?)")
    omega = np.asarray(modes.omega, dtype=float)
    lo, hi = PLAUSIBLE_LOWEST_FREQUENCY
    if omega.size and not lo <= omega.min() <= hi:
        low = float(omega.min())
        _warn(f"{prefix}lowest natural frequency omega = {low:.4g} rad/s ({low / (2 * np.pi):.4g} Hz, a period of "
              f"{2 * np.pi / low:.3g} s) is implausible for a bridge ({lo:g}-{hi:g} rad/s); frequencies in Hz "
              "written as rad/s? (omega = 2 pi f)")
    if not rho or rho <= 0 or getattr(modes, "deck_shapes", None) is None:
        return
    m, I, bending, torsion = equivalent_section(modes)
    labels = list(modes.labels)
    for value, scale, (lo, hi), name, unit, mode in (
            (m, rho * B ** 2, PLAUSIBLE_MASS_RATIO, "mass ratio m / (rho B^2)", "kg/m", bending),
            (I, rho * B ** 4, PLAUSIBLE_INERTIA_RATIO, "inertia ratio I / (rho B^4)", "kg m^2/m", torsion)):
        if np.isfinite(value) and not lo <= value / scale <= hi:
            _warn(f"{prefix}{name} = {value / scale:.3g} (mode {mode + 1}, {labels[mode]}: {value:.4g} {unit}, "
                  f"rho = {rho:g} kg/m^3, B = {B:g} m) is implausible (bridge decks: {lo:g}-{hi:g}); check "
                  + ("the air density, which is implausible itself" if not _AIR[0] <= rho <= _AIR[1] else
                     "the units of the generalized masses (tonnes for kilograms?) and of B"))
