"""Checks shared by every reader and entry point: numbers that are numbers, names that exist,
magnitudes that are not absurd, plausible air and damping, and messages without numpy reprs.

Each function raises the error class its caller passes (a :class:`~flutterlab.errors.FlutterlabError`
subclass), with the caller's ``where`` (file, entry, node, element) in front of the message.
"""

from __future__ import annotations

import difflib
import json
import math
import numbers
import os
import re
import warnings
from pathlib import Path

import numpy as np

from .errors import AnalysisInputError, FlutterlabWarning

#: Magnitude beyond which a model or modal scalar is absurd in SI units (far beyond any bridge quantity;
#: near 1e308 the element matrices overflow and the failure would be reported as something else).
ABSURD = 1e30
#: Coordinates beyond this (m) are absurd: ten times the Earth's diameter.
ABSURD_COORDINATE = 1e8
#: A damping ratio above this is almost surely a percentage (3 meaning 3 %).
MAX_DAMPING_RATIO = 0.2
#: Air density (kg/m^3) outside this range draws a FlutterlabWarning (bridge sites: 1.0-1.4).
PLAUSIBLE_AIR_DENSITY = (0.5, 2.0)


def show(value) -> str:
    """A value as a user wrote it: ``1.0`` not ``np.float64(1.0)``, ``[1.0, 2.0]`` not ``array(...)``."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    elif isinstance(value, np.generic):
        value = value.item()
    elif isinstance(value, (tuple, list)):
        return ("(%s)" if isinstance(value, tuple) else "[%s]") % ", ".join(show(v) for v in value)
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _Ragged(tuple):
    """The 'shape' of nested lists of unequal lengths (np.shape raises on them)."""

    def __repr__(self):
        return "ragged (rows of unequal length)"


def shape(value) -> tuple:
    """``np.shape(value)``, or a shape that matches nothing for ragged nested lists."""
    try:
        return np.shape(value)
    except ValueError:
        return _Ragged((-1,))


def is_ragged(value) -> bool:
    return isinstance(shape(value), _Ragged)


def ndim(value) -> int:
    return len(shape(value))


def scalar(value):
    """A 0-d numpy array as its element (``np.array(1.25)`` is a number); anything else unchanged."""
    return value.item() if isinstance(value, np.ndarray) and value.ndim == 0 else value


def is_number(value) -> bool:
    """A real number, not a bool and not text (JSON ``true`` and ``"2.1e11"`` are not numbers)."""
    value = scalar(value)
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def kind_of(value) -> str:
    """``text`` for a string (what a JSON ``"2.1e11"`` is), else the type's name."""
    return "text" if isinstance(value, str) else type(value).__name__


def is_integer(value) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))


def number(value, name: str, where: str, error, limit: float = ABSURD) -> float:
    """A finite float of magnitude at most ``limit``; a bool, a string or None is refused."""
    at = f"{where}: " if where else ""
    value = scalar(value)
    if value is None:
        raise error(f"{at}{name} is missing")
    if not is_number(value):
        raise error(f"{at}{name} must be a number, got {kind_of(value)} {show(value)}")
    result = float(value)
    if not math.isfinite(result):
        raise error(f"{at}{name} = {show(value)} is not finite")
    if abs(result) > limit:
        raise error(f"{at}{name} = {result:g} is an absurd magnitude (beyond {limit:g}); check the units")
    return result


def numbers_array(values, name: str, where: str, error, limit: float = ABSURD) -> np.ndarray:
    """An array of finite floats; bools, strings and magnitudes beyond ``limit`` are refused by index."""
    if isinstance(values, np.ndarray) and values.dtype.kind in "fiu":
        array = values  # numeric already: no bool or text inside
        flat = ()
    else:
        array = np.asarray(values, dtype=object)
        flat = array.reshape(-1)
    for k, value in enumerate(flat):
        if not is_number(value):
            raise error(f"{where}: {name}{_index(array, k)} must be a number, got {kind_of(value)} {show(value)}")
    result = np.asarray(array.tolist() if array.dtype == object else array, dtype=float).reshape(array.shape)
    bad = np.flatnonzero(~np.isfinite(result.reshape(-1)))
    if bad.size:
        raise error(f"{where}: {name}{_index(array, bad[0])} is not finite")
    big = np.flatnonzero(np.abs(result.reshape(-1)) > limit)
    if big.size:
        k = int(big[0])
        raise error(f"{where}: {name}{_index(array, k)} = {result.reshape(-1)[k]:g} is an absurd magnitude "
                    f"(beyond {limit:g}); check the units")
    return result


def _index(array: np.ndarray, flat: int) -> str:
    if array.ndim == 0:
        return ""
    return "[" + ", ".join(str(int(i)) for i in np.unravel_index(int(flat), array.shape)) + "]"


#: Non-finite values written out in a table's cell (a reader refuses them by name).
WRITTEN_NONFINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}


def cell_number(text: str, where: str, error, empty_means: str = "there is no value") -> float:
    """A finite float from a CSV cell, or ``error`` naming ``where`` (file, row, column) and why not."""
    cell = str(text).strip()
    if cell.lower() in WRITTEN_NONFINITE:
        raise error(f"{where}: '{cell}' written out; leave the cell empty if {empty_means}")
    try:
        value = float(cell)
    except ValueError:
        raise error(f"{where}: '{cell}' is not a number") from None
    if not math.isfinite(value):
        raise error(f"{where}: '{cell}' overflows (not a finite number)")
    return value


def read_text(path, reader: str, error, what: str = "a CSV file") -> tuple[str, str]:
    """``(source, text)`` of the UTF-8 text file ``path`` (a BOM allowed), or ``error`` saying why not."""
    source = str(file_path(path, reader, error))
    try:
        return source, Path(source).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise error(f"{source}: no such file") from None
    except IsADirectoryError:
        raise error(f"{source}: is a directory, not {what}") from None
    except (OSError, UnicodeDecodeError) as failure:
        raise error(f"{source}: cannot be read as UTF-8 text ({failure})") from None


def read_json(path, reader: str, error, what: str):
    """``(where, data)``: the JSON file ``path`` parsed, or ``error`` saying why not.

    ``reader`` names the caller in the message for a wrong argument type, ``what`` the kind
    of file ("a model file"); NaN and Infinity, which Python's json accepts, are refused
    with their line.
    """
    where = str(file_path(path, reader, error))
    try:
        text = Path(where).read_text(encoding="utf-8")
    except OSError as failure:
        raise error(f"{where}: cannot read {what} ({failure.strerror})") from None
    except UnicodeDecodeError:
        raise error(f"{where}: not UTF-8 text ({what} is JSON)") from None

    def reject(name):
        raise error(f"{where}: {json_constant(name, text)}")

    try:
        data = json.loads(text, parse_constant=reject)
    except json.JSONDecodeError as failure:
        raise error(f"{where}: not valid JSON (line {failure.lineno}, column {failure.colno}: {failure.msg})") from None
    return where, data


def json_constant(name: str, text: str) -> str:
    """The message for NaN or Infinity in a JSON file (Python's json accepts them; JSON does not)."""
    found = re.search(r"(?<![\w\"])-?" + re.escape(name.lstrip("-")) + r"(?![\w\"])", text)
    line = f"line {text.count(chr(10), 0, found.start()) + 1}: " if found else ""
    return f"{line}{name} is not a number JSON allows; write a finite number"


def nearest(name, valid) -> str:
    """`` (did you mean 'omega'?)`` for a misspelt key, else ``""``."""
    close = difflib.get_close_matches(str(name), [str(v) for v in valid], n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def known_keys(entry: dict, allowed, where: str, error) -> None:
    """Refuse unknown keys, naming the nearest valid one (unknown keys are usually typos)."""
    for key in entry:
        if key not in allowed:
            raise error(f"{where}: unknown key '{key}'{nearest(key, allowed)}; valid keys: "
                        f"{', '.join(sorted(allowed))}")


def choice(value, options, name: str, error, where: str = ""):
    """``value`` when it is one of the string ``options``, else an error listing them (and the nearest)."""
    if isinstance(value, str) and value in options:
        return value
    hint = nearest(value, options) if isinstance(value, str) else ""
    at = f"{where}: " if where else ""
    raise error(f"{at}{name}={show(value)}{hint}: use one of {', '.join(map(repr, options))}")


def range_pair(value, name: str, where: str, error) -> tuple[float, float]:
    """``(low, high)``: two positive finite numbers, low < high."""
    if isinstance(value, (str, dict)) or shape(value) != (2,):
        raise error(f"{where}: {name} must be (low, high), got {show(value)}")
    low, high = numbers_array(value, name, where, error)
    if not 0 < low < high:
        raise error(f"{where}: {name} = ({low:g}, {high:g}) must be positive and increasing")
    return float(low), float(high)


def file_path(path, reader: str, error):
    """``path`` when it is a str or os.PathLike, else an error saying what ``reader`` needs."""
    if isinstance(path, (str, os.PathLike)):
        return path
    raise error(f"{reader} needs a file path (str or pathlib.Path), got {type(path).__name__} {show(path)}")


def air_density(rho, where: str = "") -> float:
    """Air density in kg/m^3: finite and positive; a FlutterlabWarning outside 0.5-2 kg/m^3.

    ``rho = 0`` (still air: the branches are the damped structural modes) is accepted with a warning.
    """
    value = number(rho, "air density rho", where, AnalysisInputError)
    prefix = f"{where}: " if where else ""
    if value < 0:
        raise AnalysisInputError(f"{prefix}air density rho = {value:g} kg/m^3 is negative")
    lo, hi = PLAUSIBLE_AIR_DENSITY
    if value == 0:
        warnings.warn(f"{prefix}rho = 0: still air, no aerodynamic forces, so no flutter can be found",
                      FlutterlabWarning, stacklevel=4)
    elif not lo <= value <= hi:
        warnings.warn(f"{prefix}air density rho = {value:g} kg/m^3 is implausible (air at bridge sites: "
                      f"1.0-1.4 kg/m^3); check the units", FlutterlabWarning, stacklevel=4)
    return value


def damping_ratio(value, where: str = "damping") -> float:
    """One damping ratio: a number, or a percentage written as text (``"3%"``); refused above 0.2.

    A ratio above :data:`MAX_DAMPING_RATIO` is almost surely a percentage; a real one that large
    (a dashpot, an overdamped test) is given as a percentage string, e.g. ``"50%"`` for 0.5.
    """
    ratio, marked = percentage(value, where)
    if ratio < 0:
        raise AnalysisInputError(f"{where} = {show(value)}: a damping ratio cannot be negative")
    if ratio > MAX_DAMPING_RATIO and not marked:
        raise AnalysisInputError(
            f"{where} = {ratio:g} is not a plausible damping ratio (above {MAX_DAMPING_RATIO:g}): if you meant "
            f"{ratio:g} %, give {ratio / 100:g}; to use the ratio {ratio:g} as such, write it as a "
            f"percentage, '{ratio * 100:g}%'"
        )
    return ratio


def per_mode_damping_ratios(values, where) -> np.ndarray:
    """One damping ratio per mode (``where``: how the errors name each): each a number or a percentage
    string, none negative; refused above MAX_DAMPING_RATIO only when every one is (almost surely
    percentages), since a Rayleigh fit legitimately overdamps the highest modes."""
    parsed = [percentage(value, where[k]) for k, value in enumerate(values)]
    xi = np.array([ratio for ratio, _ in parsed])
    negative = np.flatnonzero(xi < 0)
    if negative.size:
        k = int(negative[0])
        raise AnalysisInputError(f"{where[k]} = {xi[k]:g}: a damping ratio cannot be negative")
    if xi.size and np.all(xi > MAX_DAMPING_RATIO) and not any(marked for _, marked in parsed):
        raise AnalysisInputError(
            f"damping: every ratio is above {MAX_DAMPING_RATIO:g} (smallest {xi.min():g}), almost "
            f"surely percentages; give ratios (0.003 for 0.3 %), or mark real ones as percentages ('50%')"
        )
    return xi


def percentage(value, where: str) -> tuple[float, bool]:
    """``(ratio, marked)``: ``"3%"`` gives (0.03, True), a number (value, False)."""
    if isinstance(value, str):
        text = value.strip()
        if not text.endswith("%"):
            raise AnalysisInputError(f"{where} = {value!r} is text: give a ratio (0.003) or a percentage ('0.3%')")
        try:
            percent = float(text[:-1])
        except ValueError:
            raise AnalysisInputError(f"{where} = {value!r} is not a percentage such as '0.3%'") from None
        if not math.isfinite(percent):
            raise AnalysisInputError(f"{where} = {value!r} is not finite")
        return percent / 100, True
    return _plain(value, where), False


def _plain(value, where: str) -> float:
    value = scalar(value)
    if not is_number(value):
        raise AnalysisInputError(f"{where} must be a ratio (a number) or a percentage ('0.3%'), got "
                                 f"{type(value).__name__} {show(value)}")
    result = float(value)
    if not math.isfinite(result):
        raise AnalysisInputError(f"{where} = {show(value)} is not finite")
    return result
