r"""Inputs that are valid numbers but almost surely in the wrong units: warned, with the reason.

A flutter analysis accepts any positive mass, width and frequency, and a unit slip gives a
clean-looking wrong answer: generalized masses in tonnes (1000 times too light) flutter at a
fraction of the speed, a deck width in millimetres puts every K a thousand times off, and
frequencies in Hz read as rad/s are 2 pi too low.  Each check compares a dimensionless group
with the range bridge decks span, and warns (:class:`~flutterlab.errors.FlutterlabWarning`)
naming the quantity, its value and that range:

* the deck width ``B``;
* the mass ratio :math:`\mu = m / (\rho B^2)` and the inertia ratio :math:`\nu = I / (\rho B^4)`
  of the lowest bending and the lowest torsional mode that move the deck, with the equivalent mass
  per length of a mode :math:`m = M_r / \int (h^2 + p^2)\,ds` and inertia
  :math:`I = M_r / \int \alpha^2\,ds` (exact for a section model).  A mode is bending where its deck
  translates more than its edges move by the rotation, :math:`\int (h^2 + p^2) > (B/2)^2 \int \alpha^2`,
  torsional otherwise; one moves the deck where its equivalent mass (inertia) is within DECK_MODE of
  the least of its kind: a pylon's or a cable's mode, which hardly moves the deck, carries thousands of
  times the deck's mass per deck length and says nothing of it;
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
#: A mode moves the deck where its equivalent mass (inertia) per deck length is at most this many times
#: the least of the modes of its kind.  The three-span bridge's bending modes carry 1.0-13.5 times the least
#: (the stays' and pylons' share), its pylons' lateral modes 6.5e4 and 3.9e5 times; its torsional 1.0-1.25.
DECK_MODE = 30.0


def _warn(message):
    warnings.warn(message, FlutterlabWarning, stacklevel=4)


def equivalent_section(modes):
    """``(m, I, bending, torsion)``: the equivalent mass per length (kg/m) of the lowest bending mode that
    moves the deck, :math:`M_r / \\int (h^2 + p^2) ds`, and the equivalent inertia (kg m^2/m) of the
    lowest torsional one, :math:`M_r / \\int \\alpha^2 ds`, NaN where the modes have none; and the
    indices of those two modes (None where none)."""
    shapes = modes.deck_shapes
    w = station_weights(shapes.s, shapes.deck)
    translation = w @ (shapes.h ** 2 + shapes.p ** 2)
    rotation = w @ shapes.alpha ** 2
    mass = np.asarray(modes.generalized_mass, dtype=float)
    omega = np.asarray(modes.omega, dtype=float)
    edge = rotation * modes.B_ref ** 2 / 4  # the rotation's share at the deck's edges
    bending, torsion = translation > edge, (edge >= translation) & (rotation > 0)

    def lowest(kind, motion):
        if not kind.any():
            return np.nan, None
        equivalent = np.full(mass.shape, np.inf)
        equivalent[kind] = mass[kind] / motion[kind]
        on_deck = np.flatnonzero(equivalent <= DECK_MODE * equivalent.min())
        mode = int(on_deck[np.argmin(omega[on_deck])])
        return float(equivalent[mode]), mode

    (m, bent), (I, twisted) = lowest(bending, translation), lowest(torsion, rotation)
    return m, I, bent, twisted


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
    for value, scale, (lo, hi), name, unit, mode, kind in (
            (m, rho * B ** 2, PLAUSIBLE_MASS_RATIO, "mass ratio m / (rho B^2)", "kg/m", bending, "bending"),
            (I, rho * B ** 4, PLAUSIBLE_INERTIA_RATIO, "inertia ratio I / (rho B^4)", "kg m^2/m", torsion, "torsional")):
        if np.isfinite(value) and not lo <= value / scale <= hi:
            _warn(f"{prefix}{name} = {value / scale:.3g} (mode {mode + 1}, {labels[mode]}, the lowest "
                  f"{kind} mode that moves the deck: {value:.4g} {unit}, "
                  f"rho = {rho:g} kg/m^3, B = {B:g} m) is implausible (bridge decks: {lo:g}-{hi:g}); check "
                  + ("the air density, which is implausible itself" if not _AIR[0] <= rho <= _AIR[1] else
                     "the units of the generalized masses (tonnes for kilograms?) and of B")
                  + (", and whether that mode moves the deck at all (a pylon's or a cable's mode carries many "
                     "times the deck's mass per deck length)" if value / scale > hi else ""))
