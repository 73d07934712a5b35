"""Validation of the numbers handed to :class:`~flutterlab.modes.Modes` (clear errors, no tracebacks)."""

from __future__ import annotations

import numpy as np

from .. import _validate
from ..errors import ModesDataError


def _as_vector(values, name: str, where: str, positive: bool = False, nonnegative: bool = False) -> np.ndarray:
    if isinstance(values, (str, dict)):
        raise ModesDataError(f"{where}: {name} must be numbers, got {_validate.show(values)}")
    array = _validate.numbers_array(values, name, where, ModesDataError).reshape(-1)
    bad = np.zeros(array.shape, dtype=bool)
    kind = "finite numbers"
    if positive:
        bad |= array <= 0
        kind = "positive finite numbers"
    elif nonnegative:
        bad |= array < 0
        kind = "non-negative finite numbers"
    if bad.any():
        first = int(np.flatnonzero(bad)[0])
        raise ModesDataError(f"{where}: {name}[{first}] = {array[first]:g}; must be {kind}")
    return array


def _as_positive(value, name: str, where: str) -> float:
    number = _validate.number(value, name, where, ModesDataError)
    if number <= 0:
        raise ModesDataError(f"{where}: {name} = {number:g} must be positive")
    return number


def _as_shape_matrix(values, name: str, n: int, m: int, where: str) -> np.ndarray:
    if isinstance(values, (str, dict)):
        raise ModesDataError(f"{where}: {name} must be numbers, got {_validate.show(values)}")
    if _validate.shape(values) not in ((n, m),) + (((n,),) if m == 1 else ()):
        raise ModesDataError(
            f"{where}: {name} has shape {_validate.shape(values)}; expected (n_stations, n_modes) = ({n}, {m})"
        )
    array = _validate.numbers_array(values, name, where, ModesDataError)
    if array.ndim == 1 and m == 1:
        array = array[:, None]
    if array.shape != (n, m):
        raise ModesDataError(
            f"{where}: {name} has shape {array.shape}; expected (n_stations, n_modes) = ({n}, {m})"
        )
    return array


def _unique_labels(labels, m: int, where: str) -> list[str]:
    if not isinstance(labels, (list, tuple, np.ndarray)) or not all(isinstance(label, str) for label in labels):
        raise ModesDataError(f"{where}: labels must be a list of strings, one per mode, got {_validate.show(labels)}")
    labels = [str(label) for label in labels]
    if len(labels) != m:
        raise ModesDataError(f"{where}: {len(labels)} labels for {m} modes")
    seen = set()
    for label in labels:
        if label in seen:
            raise ModesDataError(f"{where}: the label {label!r} is used twice; labels must be unique")
        seen.add(label)
    return labels


#: The stations must spread along ``deck_axis`` over at least this fraction of their extent (the
#: diagonal of their bounding box): less, and the axis is more than about 60 degrees off the deck.
AXIS_SPREAD = 0.5


def _stations_s(stations, s, xyz, deck_axis, where: str, node_ids=None):
    """Coordinate along the deck and the positions (or None) of the stations.

    ``stations`` is s (n,) or xyz (n, 3); ``s`` and ``xyz`` say which explicitly.
    """
    if sum(value is not None for value in (stations, s, xyz)) != 1:
        raise ModesDataError(f"{where}: give the stations once: s (along the deck) or xyz (positions)")
    if stations is not None:
        if isinstance(stations, (str, dict)) or _validate.ndim(stations) not in (1, 2):
            raise ModesDataError(f"{where}: the stations must be s (n,) or xyz (n, 3), got {_validate.show(stations)}")
        s, xyz = (None, stations) if _validate.ndim(stations) == 2 else (stations, None)
    if xyz is not None:
        if _validate.ndim(xyz) != 2 or _validate.shape(xyz)[1] != 3:
            raise ModesDataError(f"{where}: xyz must be (n_stations, 3); got shape {_validate.shape(xyz)}")
        points = _validate.numbers_array(xyz, "xyz", where, ModesDataError, _validate.ABSURD_COORDINATE)
        if deck_axis is not None:
            axis = _validate.numbers_array(deck_axis, "deck_axis", where, ModesDataError)
            if axis.shape != (3,) or not np.any(axis):
                raise ModesDataError(f"{where}: deck_axis must be three numbers, not all zero")
            along = points @ (axis / np.linalg.norm(axis))
            extent = float(np.linalg.norm(np.ptp(points, axis=0))) if len(points) else 0.0
            if np.ptp(along) < AXIS_SPREAD * extent:
                raise ModesDataError(
                    f"{where}: deck_axis {_validate.show(axis.tolist())} is not the direction of the deck: the stations "
                    f"spread over {np.ptp(along):.4g} m along it, of their {extent:.4g} m extent")
            order = np.argsort(along, kind="stable")
        else:
            order = np.arange(points.shape[0])
            _in_deck_order(points, where, node_ids)
        chords = np.linalg.norm(np.diff(points[order], axis=0), axis=1)
        values = np.empty(points.shape[0])
        values[order] = np.concatenate([[0.0], np.cumsum(chords)])
        return values, points
    values = _as_vector(s, "s", where)
    return values, None


def _in_deck_order(points: np.ndarray, where: str, node_ids=None) -> None:
    """Stations listed along the deck: the polyline through them never turns back (> 90 degrees).

    Two swapped stations make it zigzag; its length would then not be the deck's.
    """
    steps = np.diff(points, axis=0)
    turns = np.flatnonzero(np.einsum("ij,ij->i", steps[:-1], steps[1:]) < 0)
    if turns.size:
        k = int(turns[0]) + 1
        ids = list(node_ids) if node_ids is not None and len(node_ids) == len(points) else None
        kind, names = ("nodes", [ids[j] for j in (k - 1, k, k + 1)]) if ids else ("stations", [k - 1, k, k + 1])
        raise ModesDataError(
            f"{where}: the stations are not in deck order: the line through {kind} {names[0]}, {names[1]} and "
            f"{names[2]} turns back at {kind[:-1]} {names[1]}; list them along the deck, or give deck_axis (three "
            f"numbers, the direction of the deck: a key of the modes file, or Modes.from_deck_samples(deck_axis=...)) "
            f"to sort them"
        )


def _nonzero_shapes(arrays: dict, labels, where: str) -> None:
    """Every mode moves the deck: an all-zero shape (h = p = alpha = 0) has no generalized stiffness."""
    moving = np.zeros(next(iter(arrays.values())).shape[1], dtype=bool)
    for values in arrays.values():
        moving |= np.any(values != 0, axis=0)
    still = np.flatnonzero(~moving)
    if still.size:
        j = int(still[0])
        name = f" ({labels[j]})" if labels is not None and j < len(labels) else ""
        raise ModesDataError(f"{where}: mode {j + 1}{name} has an all-zero shape (h, p and alpha all zero)")


def _derivatives(derivatives, where: str):
    """None (modes without aerodynamics) or flutter derivatives (an object with ``evaluate``)."""
    if derivatives is not None and not callable(getattr(derivatives, "evaluate", None)):
        hint = "; read the file with FlutterDerivatives.from_csv(path)" if isinstance(derivatives, str) else ""
        raise ModesDataError(f"{where}: derivatives must be a FlutterDerivatives or None, got "
                             f"{type(derivatives).__name__} {_validate.show(derivatives)}{hint}")
    return derivatives
