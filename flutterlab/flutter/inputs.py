"""A run's inputs, checked once and prepared: the arguments of the flutter solvers, with errors that
say what is wrong.

:func:`modal_run` turns the arguments of :func:`.multimode.multimode` into one :class:`ModalRun`
(the selected modes, rho and damping with where they came from, the aerodynamic terms, the K
grid), and :func:`direct_inputs` those of :func:`.direct.direct` into :class:`DirectInputs`; the
solvers then solve (:func:`.analysis.run`) and report (:mod:`.result`).  The p-k solvers use the
same checks (:func:`select_modes`, :func:`air_density`, ...).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

from .. import _validate
from ..defaults import AIR_DENSITY, DAMPING_RATIO
from ..errors import AnalysisInputError, ExtrapolationError, FlutterlabWarning, ModelError, ModeSelectionError
from ..fem.assembly import assemble
from ..fem.model import Model
from . import plausibility
from .grid import coarse_grid, default_range

AERO_KINDS = ("consistent", "lumped")
#: The direct solver's ``solver`` choices.
SOLVERS = ("auto", "dense", "sparse")
#: What :func:`.multimode.multimode` uses when neither the caller nor the modes give a value.
DEFAULT_RHO, DEFAULT_DAMPING = AIR_DENSITY, DAMPING_RATIO  # the names the solvers used before defaults.py


def air_density(rho) -> float:
    """Finite and non-negative; a FlutterlabWarning outside 0.5-2 kg/m^3 (:func:`flutterlab._validate.air_density`)."""
    return _validate.air_density(rho)


def _file_air_density(rho) -> float:
    """:func:`air_density` of a value read from a modes file, whose reader warned already (once is enough)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FlutterlabWarning)
        return _validate.air_density(rho)


def modes_object(modes, solver: str = "multimode"):
    """A :class:`flutterlab.modes.Modes` (or an object with its interface), or an error saying how to make one."""
    if all(hasattr(modes, name) for name in ("omega", "generalized_mass", "labels", "B_ref", "aero_terms", "select")):
        return modes
    hint = ("read a modes file with Modes.from_json(path, derivatives)" if isinstance(modes, (str, bytes))
            or hasattr(modes, "__fspath__") else "build one with flutterlab.modal(model, n) or Modes.section(...)")
    raise AnalysisInputError(f"{solver} needs a flutterlab Modes object, got {_described(modes)}; {hint}")


def model_object(model, solver: str = "direct"):
    """A :class:`flutterlab.fem.Model`, or an error saying how to make one."""
    if isinstance(model, Model):
        return model
    hint = ("read it with flutterlab.read_model(path)" if isinstance(model, (str, bytes)) or hasattr(model, "__fspath__")
            else "build one with flutterlab.Model() or read_model(path)")
    raise AnalysisInputError(f"{solver} needs a flutterlab Model, got {_described(model)}; {hint}")


def _described(value) -> str:
    """``str 'model.json'``, ``NoneType None``, ``list [1, 2]``, or just the type of anything else."""
    plain = value is None or isinstance(value, (str, bytes, list, tuple, int, float))
    return f"{type(value).__name__} {_validate.show(value)}" if plain else type(value).__name__


def decks_have_derivatives(model) -> None:
    """Every deck of ``model`` carries flutter derivatives (a Deck may omit them for modal analysis only)."""
    for deck in getattr(model, "decks", []):
        if getattr(deck, "derivatives", None) is None:
            name = f"deck {deck.name!r}" if getattr(deck, "name", None) else f"the deck of width {deck.B:g} m"
            raise ModelError(f"{name} has no flutter derivatives (derivatives=None, enough for modal analysis "
                             f"only); give it a FlutterDerivatives, e.g. FlutterDerivatives.from_csv(path) (in a "
                             f"model file, the deck's \"derivatives\": a table's CSV file or \"theodorsen\")")


def aero_kind(aero) -> str:
    return _validate.choice(aero, AERO_KINDS, "aero", AnalysisInputError)


def damping_ratios(damping, n_modes: int, names=None) -> np.ndarray:
    """One modal damping ratio for all modes, or one per selected mode (``names``: how errors name each,
    e.g. "T-S-1, mode 9").

    A ratio is a number or a percentage written as text (``"3%"``).  One ratio for all modes is
    refused above 0.2 (almost surely a percentage: ``damping=3`` meaning 3 %); per mode, only when
    every ratio is above 0.2, since a Rayleigh fit legitimately overdamps the highest modes.  A
    real ratio above 0.2 is given as a percentage string (``"50%"``).
    """
    if isinstance(damping, str) or _validate.ndim(damping) == 0 and not isinstance(damping, (list, tuple)):
        return np.full(n_modes, _validate.damping_ratio(damping, "damping"))
    if isinstance(damping, np.ndarray) and damping.ndim != 1 or not hasattr(damping, "__len__"):
        raise AnalysisInputError(f"damping must be a ratio or one ratio per mode, got {_validate.show(damping)}")
    values = list(damping)
    if len(values) != n_modes:
        raise AnalysisInputError(
            f"damping has {len(values)} ratios for {n_modes} selected modes; give one ratio or one per mode"
        )
    where = [f"damping[{k}]" + (f" ({names[k]})" if names is not None else "") for k in range(len(values))]
    return _validate.per_mode_damping_ratios(values, where)


def direct_damping(damping):
    """One ratio, or the pairs ((omega_1, xi_1), (omega_2, xi_2)) of a Rayleigh fit, checked like ratios."""
    if isinstance(damping, (tuple, list)) and len(damping) == 2 and all(_validate.ndim(p) == 1 for p in damping):
        pairs = []
        for k, pair in enumerate(damping, start=1):
            if len(pair) != 2:
                raise AnalysisInputError(f"damping pair {k} must be (omega_{k}, xi_{k}), got {_validate.show(pair)}")
            omega = _validate.number(pair[0], f"omega_{k}", f"damping pair {k}", AnalysisInputError)
            pairs.append((omega, _validate.damping_ratio(pair[1], f"damping pair {k}: xi_{k}")))
        return tuple(pairs)
    if isinstance(damping, str) or _validate.ndim(damping) == 0:
        return _validate.damping_ratio(damping, "damping")
    raise AnalysisInputError(
        f"direct: damping is one ratio or two pairs ((omega_1, xi_1), (omega_2, xi_2)), got {_validate.show(damping)}"
    )


def reduced_frequencies(K) -> np.ndarray:
    """The caller's grid: a 1-D array of finite, positive values, at least two distinct; returned ascending."""
    if isinstance(K, str) or _validate.ndim(K) > 1:
        raise AnalysisInputError(f"K must be a 1-D array of reduced frequencies, got "
                                 f"{'text' if isinstance(K, str) else f'an array of shape {_validate.shape(K)}'}")
    grid = _validate.numbers_array(np.atleast_1d(K) if _validate.ndim(K) == 0 else K, "K", "reduced frequencies",
                                   AnalysisInputError, limit=1e6)
    bad = np.flatnonzero(grid <= 0)
    if bad.size:
        raise AnalysisInputError(f"reduced frequencies must be positive; K[{int(bad[0])}] = {grid[bad[0]]:g}")
    grid = np.unique(grid)
    if grid.size < 2:
        raise AnalysisInputError("K needs at least two distinct reduced frequencies to find a crossing")
    return grid


def aero_terms_present(terms, where: str):
    """The aerodynamic terms, each with flutter derivatives (a deck without them cannot flutter)."""
    if not terms:
        raise ModelError(f"{where} has no deck elements: nothing carries aerodynamic forces")
    for k, term in enumerate(terms, start=1):
        if not callable(getattr(term.derivatives, "evaluate", None)):
            raise ModelError(
                f"{where}: deck {k} (B = {term.B:g} m) has no flutter derivatives (got "
                f"{type(term.derivatives).__name__} {_validate.show(term.derivatives)}); give the Deck a "
                f"FlutterDerivatives, e.g. FlutterDerivatives.from_csv(path)"
            )
    return list(terms)


def extrapolation_policy(derivatives) -> str:
    """The derivatives' policy beyond their measured range ("raise" unless they say otherwise)."""
    for name in ("extrapolate", "extrapolation"):
        value = getattr(derivatives, name, None)
        if isinstance(value, str):
            return value
    return "raise"


def deck_ranges(terms, B_ref: float) -> list[tuple[float, float]]:
    """Each deck's measured range, in the reduced frequency of the analysis (width B_ref)."""
    ranges = []
    for term in terms:
        lo, hi = getattr(term.derivatives, "K_range", (0.0, np.inf))
        scale = B_ref / term.B
        ranges.append((float(lo) * scale, float(hi) * scale))
    return ranges


def within_measured_range(terms, K: np.ndarray, B_ref: float) -> None:
    """Refuse, before any solve, a K outside a deck's measured range under extrapolate="raise"."""
    for term, (lo, hi) in zip(terms, deck_ranges(terms, B_ref)):
        if extrapolation_policy(term.derivatives) != "raise":
            continue
        tol = 1e-12 * max(hi if np.isfinite(hi) else 1.0, 1.0)
        if K.min() < lo - tol or K.max() > hi + tol:
            scale = term.B / B_ref
            raise ExtrapolationError(
                f"the K grid [{K.min():.6g}, {K.max():.6g}] (deck width {term.B:g} m: "
                f"[{K.min() * scale:.6g}, {K.max() * scale:.6g}]) leaves the measured range of the "
                f"flutter derivatives [{lo * scale:.6g}, {hi * scale:.6g}] "
                f"(in the analysis' K: [{lo:.6g}, {hi:.6g}]); narrow K or choose an extrapolation policy "
                f"(FlutterDerivatives.from_csv(..., extrapolate='hold' or 'linear'); command line: --extrapolate hold)"
            )


def frequency_grid(K, terms, B_ref: float) -> tuple[np.ndarray, bool]:
    """``(grid, refine)``: the caller's K (checked, not refined), or the derivatives' measured range
    swept coarsely and refined near zero damping (:mod:`.grid`); refused under extrapolate="raise"
    when it leaves a deck's measured range."""
    if K is None:
        grid, refine = coarse_grid(*default_range(deck_ranges(terms, B_ref))), True
    else:
        grid, refine = reduced_frequencies(K), False
    within_measured_range(terms, grid, B_ref)
    return grid, refine


def select_modes(modes, use):
    """``modes.select(use)``: the selection is checked there (:meth:`Modes.select`); None: all."""
    if use is None:
        return modes
    selected = modes.select(use)
    if len(selected.omega) == 0:
        raise ModeSelectionError(f"the mode selection {_validate.show(use)} selects no mode")
    return selected


def analysis_context(modes, rho=None, damping=None) -> dict:
    """The air density and damping ratio to use, and where each came from.

    Precedence: the caller's value; else the one the modes' source gives
    (``Modes.rho``, ``Modes.damping_ratio``: "rho" and "damping_ratio" of a modes or
    section JSON file); else :data:`DEFAULT_RHO` / :data:`DEFAULT_DAMPING`.  A caller's
    value that differs from the file's is used, and the record keeps the file's value
    (``rho_file``, ``damping_file``) so that the result says so.
    """
    where = (getattr(modes, "metadata", None) or {}).get("file", "the modes")
    context = {}
    for name, given, from_modes, default in (("rho", rho, getattr(modes, "rho", None), DEFAULT_RHO),
                                             ("damping", damping, getattr(modes, "damping_ratio", None),
                                              DEFAULT_DAMPING)):
        if given is not None:
            value, source = given, "caller"
            if from_modes is not None and not _same(given, from_modes):
                context[f"{name}_file"] = from_modes
                source = f"caller (overrides {from_modes!r} of {where})"
        elif from_modes is not None:
            value, source = from_modes, str(where)
        else:
            value, source = default, "default"
        context[name], context[f"{name}_source"] = value, source
    return context


def _same(a, b) -> bool:
    try:
        return bool(np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float)))
    except (TypeError, ValueError):  # not numbers: the checks of this module say what is wrong
        return False


def _from_source(check, context, name, *args):
    """``check(value, *args)``; a bad value that came from a file names the file."""
    try:
        return check(context[name], *args)
    except AnalysisInputError as error:
        source = context[f"{name}_source"]
        if source in ("caller", "default") or source.startswith("caller"):
            raise
        raise AnalysisInputError(f"{source}: {error}") from None


@dataclass(frozen=True)
class ModalRun:
    """A multi-mode run's inputs, checked and prepared (:func:`modal_run`)."""

    #: the selected modes, and their numbers in the file (from 1; a selection keeps them)
    modes: object
    numbers: np.ndarray
    rho: float
    #: one damping ratio per selected mode
    xi: np.ndarray
    aero: str
    #: the aerodynamic terms (one per deck), each with flutter derivatives, and the reference width
    terms: list
    B_ref: float
    #: the K grid, and whether it is the default one (then refined near zero damping)
    grid: np.ndarray
    refine_grid: bool
    #: the values used and where they came from (:func:`analysis_context`): ``result.inputs``
    record: dict = field(default_factory=dict)

    @property
    def omega(self) -> np.ndarray:
        return np.asarray(self.modes.omega, dtype=float)


def modal_run(modes, use=None, rho=None, damping=None, K=None, aero="consistent", solver="multimode") -> ModalRun:
    """The arguments of :func:`.multimode.multimode` (or of ``solver``, which takes the same), every one
    checked once, as a :class:`ModalRun`."""
    modes = modes_object(modes, solver)
    context = analysis_context(modes, rho, damping)
    read_from_file = context["rho_source"] == str((getattr(modes, "metadata", None) or {}).get("file"))
    rho = _from_source(_file_air_density if read_from_file else air_density, context, "rho")
    aero = aero_kind(aero)
    every = list(modes.labels)
    modes = select_modes(modes, use)
    numbers = np.array([every.index(label) + 1 for label in modes.labels])
    plausibility.check_modes(modes, rho, "multimode")
    xi = _from_source(damping_ratios, context, "damping", len(modes.omega),
                      [f"{label}, mode {number}" for label, number in zip(modes.labels, numbers)])
    terms = aero_terms_present(modes.aero_terms(aero), "the modes' structure")
    B_ref = float(modes.B_ref)
    grid, refine_grid = frequency_grid(K, terms, B_ref)
    return ModalRun(modes, numbers, rho, xi, aero, terms, B_ref, grid, refine_grid,
                    {**context, "rho": rho, "damping": context["damping"]})


@dataclass(frozen=True)
class DirectInputs:
    """The arguments of :func:`.direct.direct` once every one is checked, with the model's assembly."""

    model: object
    rho: float
    aero: str
    #: one ratio, or the pairs ((omega_1, xi_1), (omega_2, xi_2)) of a Rayleigh fit
    damping: object
    asm: object
    #: the aerodynamic terms (one per deck), each with flutter derivatives
    terms: list


def direct_inputs(model, rho, aero, damping, solver, n_branches) -> DirectInputs:
    """The arguments of :func:`.direct.direct` once every one is checked (:class:`DirectInputs`)."""
    model = model_object(model, "direct")
    decks_have_derivatives(model)
    rho, aero = air_density(rho), aero_kind(aero)
    damping = direct_damping(damping)
    if solver not in SOLVERS:
        raise AnalysisInputError(f"direct: solver must be one of {SOLVERS}, got {_validate.show(solver)}")
    if n_branches is not None and not (_validate.is_integer(n_branches) and n_branches >= 1):
        raise AnalysisInputError(f"direct: n_branches must be a positive integer or None, got {_validate.show(n_branches)}")
    asm = assemble(model)
    return DirectInputs(model, rho, aero, damping, asm, aero_terms_present(asm.aero_terms(aero), "the model"))
