r"""The wind file: turbulence, static coefficients and admittance of a buffeting run, in one JSON file.

::

    {
      "turbulence": {"Iu": 0.1, "Iw": 0.05, "Lux": 200, "Lwx": 20, "spectrum": "von_karman",
                     "Cuy": 10, "Cwy": 6.5, "Cuz": 10, "Cwz": 3},
      "coefficients": {"B": 31, "D": 4, "CD": 0.36, "CL": -0.21, "CM": 0.12,
                       "dCD": -1.17, "dCL": 4.23, "dCM": 1.22},
      "admittance": "davenport"
    }

``"coefficients"`` is either that object (wind-tunnel convention, slopes per radian) or a table:
``{"file": "coefficients.csv", "incidence": 0, "B": 31, "D": 4}`` (or only the file name as a
string), a path relative to the wind file, read by :meth:`StaticCoefficients.from_csv`.  It may be
left out when the coefficients come from elsewhere (``flutterlab buffeting --coefficients C.csv``).
``"admittance"`` (default ``"unity"``) is one of :data:`flutterlab.wind.ADMITTANCES`.  Every mistake
is a :class:`WindDataError` naming the file and the key (data/README.md, "Wind JSON").
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from .. import _validate
from ..errors import WindDataError
from .admittance import ADMITTANCES
from .coefficients import StaticCoefficients
from .turbulence import SPECTRA, Turbulence

TOP_KEYS = ("turbulence", "coefficients", "admittance", "description")
TURBULENCE_KEYS = ("Iu", "Iw", "Lux", "Lwx", "spectrum", "Cuy", "Cwy", "Cuz", "Cwz", "Au", "Aw")
COEFFICIENT_KEYS = ("B", "D", "CD", "CL", "CM", "dCD", "dCL", "dCM", "incidence")
TABLE_KEYS = ("file", "incidence", "B", "D")


@dataclass(frozen=True)
class Wind:
    """What a wind file holds: ``turbulence``, ``coefficients`` (None when the file gives none),
    ``admittance`` (a name) and the file ``path``."""

    turbulence: Turbulence
    coefficients: Optional[StaticCoefficients]
    admittance: str
    path: Path


def _object(value, where):
    if not isinstance(value, dict):
        raise WindDataError(f"{where} must be a JSON object, got {_validate.kind_of(value)} {_validate.show(value)}")
    return value


def _numbers(entry, keys, where, required=()):
    for key in required:
        if key not in entry:
            raise WindDataError(f"{where}: missing '{key}'")
    out = {}
    for key in keys:
        if key not in entry or key == "spectrum" or key == "file":
            continue
        value = entry[key]
        if not _validate.is_number(value) or isinstance(value, bool):
            raise WindDataError(f"{where}.{key} must be a number, got {_validate.kind_of(value)} "
                                f"{_validate.show(value)}")
        out[key] = float(value)
    return out


def _rewhere(error, where, constructor=""):
    """A constructor's message, prefixed with the file and key it came from instead of ``constructor``
    (how the constructor's own messages begin, when they do)."""
    text = str(error)
    if constructor and text.startswith(constructor + ": "):
        text = text[len(constructor) + 2:]
    return WindDataError(f"{where}: {text}")


def read_wind(path) -> Wind:
    """Read a wind file (module docstring); errors name the file and the key."""
    where, data = _validate.read_json(path, "read_wind", WindDataError, "a wind file")
    _object(data, where)
    _validate.known_keys(data, TOP_KEYS, where, WindDataError)
    if "turbulence" not in data:
        raise WindDataError(f"{where}: missing 'turbulence' (Iu, Iw, Lux, Lwx, ...)")
    here = f"{where}: turbulence"
    entry = _object(data["turbulence"], here)
    _validate.known_keys(entry, TURBULENCE_KEYS, here, WindDataError)
    values = _numbers(entry, TURBULENCE_KEYS, here, required=("Iu", "Iw"))
    spectrum = entry.get("spectrum", "von_karman")
    _validate.choice(spectrum, SPECTRA, "spectrum", WindDataError, here)
    try:
        turbulence = Turbulence(**values, spectrum=spectrum)
    except WindDataError as error:
        raise _rewhere(error, here, "Turbulence") from None

    admittance = data.get("admittance", "unity")
    _validate.choice(admittance, ADMITTANCES, "admittance", WindDataError, where)
    coefficients = None
    if "coefficients" in data:
        coefficients = _coefficients(data["coefficients"], Path(where), f"{where}: coefficients")
    return Wind(turbulence, coefficients, admittance, Path(where))


def _coefficients(entry, path, here) -> StaticCoefficients:
    if isinstance(entry, str):
        entry = {"file": entry}
    entry = _object(entry, here)
    if "file" in entry:
        _validate.known_keys(entry, TABLE_KEYS, here, WindDataError)
        if not isinstance(entry["file"], str) or not entry["file"].strip():
            raise WindDataError(f"{here}.file must be the path of a coefficient table (CSV), got "
                                f"{_validate.show(entry['file'])}")
        values = _numbers(entry, TABLE_KEYS, here)
        table = Path(entry["file"])
        table = table if table.is_absolute() else path.parent / table
        try:
            return StaticCoefficients.from_csv(table, incidence=values.get("incidence", 0.0), B=values.get("B"),
                                               D=values.get("D"))
        except WindDataError as error:
            raise _rewhere(error, f"{here}.file") from None
    _validate.known_keys(entry, COEFFICIENT_KEYS, here, WindDataError)
    values = _numbers(entry, COEFFICIENT_KEYS, here, required=("B", "D", "CD", "CL", "CM"))
    try:
        return StaticCoefficients(**values, source=f"{path}")
    except WindDataError as error:
        raise _rewhere(error, here, StaticCoefficients.where(f"{path}")) from None
