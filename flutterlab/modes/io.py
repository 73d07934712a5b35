"""Reading modal data from JSON files (formats in data/modes/README.md); no pickle, no eval."""

from __future__ import annotations


import numpy as np

from .. import _validate
from ..errors import FlutterlabError, ModesDataError
from .shapes import COMPONENTS


#: Keys of a modes-at-deck-nodes file, of its entries, and of a section-model file (data/modes/README.md).
DECK_SAMPLES_KEYS = {"description", "notes", "units", "B", "rho", "damping_ratio", "deck_nodes", "modes", "labels",
                     "deck_axis"}
DECK_NODE_KEYS = {"id", "x", "y", "z"}
MODE_KEYS = {"mode", "omega", "generalized_mass", "h", "p", "alpha"}
SECTION_MODEL_KEYS = {"description", "notes", "units", "B", "rho", "damping_ratio", "mass", "omega"}
SECTION_DOF_KEYS = {"h", "p", "alpha"}


def _read_json(path, reader, what="a modes file"):
    where, data = _validate.read_json(path, reader, ModesDataError, what)
    if not isinstance(data, dict):
        raise ModesDataError(f"{where}: the top level must be a JSON object")
    return data, where


def _known(data, allowed, where) -> None:
    if not isinstance(data, dict):
        raise ModesDataError(f"{where} must be a JSON object, got {type(data).__name__}")
    _validate.known_keys(data, allowed, where, ModesDataError)


def _json_number(data, key, where, limit=_validate.ABSURD) -> float:
    if not isinstance(data, dict) or key not in data:
        raise ModesDataError(f"{where}: missing '{key}'")
    value = data[key]
    label = f"{where}.{key}" if ": " in where else f"{where}: {key}"  # top level: "file.json: B"
    if not _validate.is_number(value):
        raise ModesDataError(f"{label} must be a number, got {_validate.kind_of(value)} {_validate.show(value)}")
    if not np.isfinite(value):
        raise ModesDataError(f"{label} = {value!r} is not a finite number")
    if abs(value) > limit:
        raise ModesDataError(f"{label} = {value:g} is an absurd magnitude (beyond {limit:g}); check the units")
    return float(value)


def _check_settings(data, where, n_modes) -> None:
    """The file's air density and damping ratio, when given, pass the solvers' plausibility checks:
    one damping ratio, or a list of one per mode of the file (``n_modes``, in the file's order)."""
    try:
        if "rho" in data:
            _validate.air_density(_json_number(data, "rho", where), where)
        if isinstance(data.get("damping_ratio"), list):
            ratios = data["damping_ratio"]
            if len(ratios) != n_modes:
                raise ModesDataError(f"{where}: damping_ratio has {len(ratios)} values, one per mode needs "
                                     f"{n_modes} (or give one ratio for all)")
            for k, ratio in enumerate(ratios):
                if not (_validate.is_number(ratio) and np.isfinite(ratio)):
                    raise ModesDataError(f"{where}: damping_ratio[{k}] must be a finite number, got "
                                         f"{_validate.kind_of(ratio)} {_validate.show(ratio)}")
            # the analysis' rule for one ratio per mode (a Rayleigh fit's high modes may exceed 0.2)
            _validate.per_mode_damping_ratios(ratios, [f"{where}: damping_ratio[{k}]" for k in range(len(ratios))])
        elif "damping_ratio" in data:
            _validate.damping_ratio(_json_number(data, "damping_ratio", where), f"{where}: damping_ratio")
    except ModesDataError:
        raise
    except FlutterlabError as error:
        raise ModesDataError(str(error)) from None


def _no_repeats(ids, entries, key, where) -> None:
    """Refuse an id given twice, naming both entries: ``ids`` is pairs (entry index, id)."""
    seen = {}
    for k, value in ids:
        if value in seen:
            raise ModesDataError(f"{where}: {entries}[{k}].{key} = {value} repeats {entries}[{seen[value]}]")
        seen[value] = k


def _json_id(entry, key, where, default):
    value = entry.get(key, default)
    if not _validate.is_integer(value):
        raise ModesDataError(f"{where}.{key} = {value!r}: an id is an integer")
    return int(value)


def _json_positive(data, key, where) -> float:
    value = _json_number(data, key, where)
    if value <= 0:
        label = f"{where}.{key}" if ": " in where else f"{where}: {key}"
        raise ModesDataError(f"{label} = {value!r} must be positive")
    return value


def _json_list(data, key, where) -> list:
    if not isinstance(data, dict) or key not in data:
        raise ModesDataError(f"{where}: missing '{key}'")
    value = data[key]
    if not isinstance(value, list):
        label = f"{where}.{key}" if ": " in where else f"{where}: {key}"  # top level: "file.json: modes"
        raise ModesDataError(f"{label} must be a list, got {_validate.kind_of(value)} {_validate.show(value)}")
    return value


def _metadata(data: dict, path) -> dict:
    metadata = {key: data[key] for key in ("description", "rho", "damping_ratio") if key in data}
    metadata["file"] = str(path)
    return metadata


def _shape_column(entry: dict, name: str, n: int, here: str) -> np.ndarray:
    values = _json_list(entry, name, here)
    if len(values) != n:
        raise ModesDataError(f"{here}.{name} has {len(values)} values, deck_nodes has {n}")
    nested = next((k for k, v in enumerate(values) if isinstance(v, (list, dict))), None)
    if nested is not None:
        raise ModesDataError(f"{here}.{name}[{nested}] is {_validate.kind_of(values[nested])} "
                             f"{_validate.show(values[nested])}: give one number per deck node")
    return _validate.numbers_array(values, name, here, ModesDataError)


def read_deck_samples(path) -> tuple[str, dict]:
    """``(where, fields)`` of a modes-at-deck-nodes file, fields as keywords of ``Modes.from_deck_samples``."""
    data, where = _read_json(path, "Modes.from_json")
    _known(data, DECK_SAMPLES_KEYS, where)
    _check_settings(data, where, len(data["modes"]) if isinstance(data.get("modes"), list) else None)
    B = _json_positive(data, "B", where)
    nodes = _json_list(data, "deck_nodes", where)
    for k, node in enumerate(nodes):
        _known(node, DECK_NODE_KEYS, f"{where}: deck_nodes[{k}]")
    xyz = np.array([[_json_number(node, key, f"{where}: deck_nodes[{k}]", _validate.ABSURD_COORDINATE)
                     for key in "xyz"] for k, node in enumerate(nodes)]).reshape(-1, 3)
    node_ids = [_json_id(node, "id", f"{where}: deck_nodes[{k}]", k + 1) for k, node in enumerate(nodes)]
    _no_repeats(enumerate(node_ids), "deck_nodes", "id", where)
    entries = _json_list(data, "modes", where)
    if not entries:
        raise ModesDataError(f"{where}: 'modes' is empty")
    if len(nodes) < 2:
        raise ModesDataError(f"{where}: {len(nodes)} deck node{'' if len(nodes) == 1 else 's'}; the integrals along the deck need 2 at least")
    omega, generalized_mass, columns = [], [], {name: [] for name in COMPONENTS}
    numbers = [(j, _json_id(entry, "mode", f"{where}: modes[{j}]", None)) for j, entry in enumerate(entries)
               if isinstance(entry, dict) and "mode" in entry]
    _no_repeats(numbers, "modes", "mode", where)
    for j, entry in enumerate(entries):
        here = f"{where}: modes[{j}]"
        _known(entry, MODE_KEYS, here)
        omega.append(_json_positive(entry, "omega", here))
        generalized_mass.append(_json_positive(entry, "generalized_mass", here))
        for name in COMPONENTS:
            columns[name].append(_shape_column(entry, name, len(nodes), here))
    labels = data.get("labels")
    if labels is not None and not (isinstance(labels, list) and all(isinstance(x, str) for x in labels)):
        raise ModesDataError(f"{where}: labels must be a list of strings, one per mode")
    deck_axis = data.get("deck_axis")  # three numbers: sort the stations along it (checked by the reader)
    fields = dict(omega=omega, generalized_mass=generalized_mass, B=B, xyz=xyz, node_ids=node_ids,
                  labels=labels, metadata=_metadata(data, path), deck_axis=deck_axis,
                  **{name: np.column_stack(columns[name]) for name in COMPONENTS})
    return where, fields


def read_section_model(path) -> dict:
    """Keywords of ``Modes.section`` from a section-model file."""
    data, where = _read_json(path, "Modes.section_from_json", "a section-model file")
    _known(data, SECTION_MODEL_KEYS, where)
    _check_settings(data, where, len(data["omega"]) if isinstance(data.get("omega"), dict) else None)
    B = _json_positive(data, "B", where)
    mass, omega = data.get("mass"), data.get("omega")
    for name, value in (("mass", mass), ("omega", omega)):
        if not isinstance(value, dict):
            raise ModesDataError(f"{where}: '{name}' must be an object with h, alpha (and p)")
        _known(value, SECTION_DOF_KEYS, f"{where}: {name}")
    three = "p" in omega or "p" in mass
    return dict(
        B=B,
        mass=_json_positive(mass, "h", f"{where}: mass"),
        inertia=_json_positive(mass, "alpha", f"{where}: mass"),
        omega_h=_json_positive(omega, "h", f"{where}: omega"),
        omega_alpha=_json_positive(omega, "alpha", f"{where}: omega"),
        omega_p=_json_positive(omega, "p", f"{where}: omega") if three else None,
        mass_p=_json_positive(mass, "p", f"{where}: mass") if three else None,
        metadata=_metadata(data, path),
    )
