"""``flutterlab check``: what an input file holds, or what is wrong with it, read as the analyses read it.

A one-shot command starts fast: this module imports only the derivative tables' reader at load
time; the modes and finite-element readers (pandas, scipy.sparse) load through the package's lazy
names (``flutterlab.Modes``, ``flutterlab.read_model``, ...) when a JSON file is checked, and the
solvers not at all (tests/test_cli.py checks what ``flutterlab check table.csv`` imports).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

import flutterlab
from ..errors import FlutterlabError
from ..conventions import DERIVATIVE_NAMES
from ..defaults import AIR_DENSITY
from ..derivatives import FlutterDerivatives

#: The units of the columns of the tables the command writes and shows, in their headers.
CSV_UNITS = {"K": "K (-)", "U": "U (m/s)", "sigma": "sigma (1/s)", "omega": "omega (rad/s)",
             "log_decrement": "log_decrement (-)", "damping_ratio": "damping_ratio (-)",
             "U_interp": "U_interp (m/s)", "omega_interp": "omega_interp (rad/s)", "K_interp": "K_interp (-)",
             "amplitude": "amplitude (-)", "mass_weighted": "mass_weighted (-)", "phase_deg": "phase (deg)",
             "energy_share": "energy_share (-)", "f_Hz": "f (Hz)", "generalized_mass": "generalized mass (kg, kg m^2)"}


def check_file(path, missing="error", extrapolate="raise") -> list[str]:
    """What a derivative or static-coefficient table (.csv), a modes, section, model or wind file (.json)
    holds, as plain lines (a derivative table read with ``missing`` and ``extrapolate`` as
    :meth:`FlutterDerivatives.from_csv`)."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        if "incidence" in _header(path):
            return _check_coefficients(path)
        return _check_derivatives(path, missing, extrapolate)
    if path.suffix.lower() != ".json":
        raise FlutterlabError(f"{path}: give a derivative or static-coefficient table (.csv) or a modes, section, "
                              "model or wind file (.json)")
    data = _json_object(path)
    if data.get("format") == "flutterlab-model" or "nodes" in data or "elements" in data:
        return _check_model(path, missing, extrapolate)
    if "modes" in data or "deck_nodes" in data:
        return _check_modes(path, "modes")
    if "mass" in data or "omega" in data:
        return _check_modes(path, "section")
    if "turbulence" in data:
        return _check_wind(path)
    raise FlutterlabError(f"{path}: neither a model ('nodes', 'elements'), a modes file ('deck_nodes', 'modes'), "
                          "a section model ('mass', 'omega') nor a wind file ('turbulence')")


def _header(path) -> list[str]:
    """The column names of a CSV table (its first line that is neither empty nor a comment), to tell a
    static-coefficient table from a derivative table; [] where there is none (the reader says why)."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return []
    line = next((line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")), "")
    return [cell.strip() for cell in line.split(",")]


def _json_object(path) -> dict:
    """The top-level object of a JSON file, only to tell which reader it is for (the reader checks the rest)."""

    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise FlutterlabError(f"{path}: cannot read ({error.strerror})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise FlutterlabError(f"{path}: not valid JSON ({error})") from None
    if not isinstance(data, dict):
        raise FlutterlabError(f"{path}: the top level must be a JSON object")
    return data


def _distinct(values) -> np.ndarray:
    """``np.unique(values)`` of a plain array, without its import of numpy.ma (about 15 ms of a
    check's start, issue 22): sorted, each value once."""
    values = np.sort(values)
    return values[np.concatenate(([True], values[1:] != values[:-1]))] if values.size else values


def _check_derivatives(path, missing="error", extrapolate="raise") -> list[str]:
    fd = FlutterDerivatives.from_csv(path, missing=missing, extrapolate=extrapolate)
    lo, hi = fd.K_range
    abscissae = {name: fd.measured(name)[0] for name in DERIVATIVE_NAMES}
    points = {name: len(K) for name, K in abscissae.items()}
    rows = _distinct(np.concatenate([K for K in abscissae.values() if len(K)])) if any(points.values()) else np.array([])
    measured = [f"{name} ({n})" for name, n in points.items() if n]
    others = [name for name, n in points.items() if not n]
    fewest = min((n for n in points.values() if n), default=0)
    per = f"{fewest}" if fewest == max(points.values()) else f"{fewest} to {max(points.values())}"
    lines = [f"{path}: flutter-derivative table, {rows.size} reduced frequencies (rows), {per} points per derivative",
             f"  every derivative measured for K = B omega / U from {lo:.5g} to {hi:.5g} (-), "
             f"Ured = 2 pi / K from {2 * np.pi / hi:.4g} to {2 * np.pi / lo:.4g} (-)"]
    if rows.size and (rows.min() < lo * (1 - 1e-12) or rows.max() > hi * (1 + 1e-12)):
        lines.append(f"  the rows reach K from {rows.min():.5g} to {rows.max():.5g} (Ured {2 * np.pi / rows.max():.4g} "
                     f"to {2 * np.pi / rows.min():.4g}) for some derivatives only")
    lines.append(f"  tabulated (points): {', '.join(measured) or 'none'}")
    if others:
        lines.append(f"  not in the table (zero): {', '.join(others)}")
    return lines


def _check_modes(path, kind) -> list[str]:
    modes = flutterlab.Modes.from_json(path) if kind == "modes" else flutterlab.Modes.section_from_json(path)
    lines = [f"{path}: {'modes sampled at deck nodes' if kind == 'modes' else 'section model'}, "
             f"{len(modes)} modes, B = {modes.B_ref:g} m"]
    if kind == "modes":
        lines.append(f"  {len(modes.deck_shapes.s)} deck stations over {modes.deck_shapes.s.max() - modes.deck_shapes.s.min():.6g} m")
    lines.append(f"  rho = {modes.rho if modes.rho is not None else f'(not given: {AIR_DENSITY:g})'}, "
                 f"damping_ratio = {modes.damping_ratio if modes.damping_ratio is not None else '(not given: 0)'}")
    table = modes.table[["label", "omega", "f_Hz", "generalized_mass"]].rename(columns=CSV_UNITS)
    lines += ["  " + line for line in table.to_string(float_format=lambda v: f"{v:.5g}").splitlines()]
    return lines


def _check_wind(path) -> list[str]:
    from ..wind import read_wind  # scipy.interpolate: only for a wind file

    wind = read_wind(path)
    t = wind.turbulence
    lines = [f"{path}: wind file, admittance {wind.admittance}", f"  turbulence: {t.summary()}",
             "  coherence decays: " + (f"Cuy = {t.Cuy:g}, Cwy = {t.Cwy:g}, Cuz = {t.Cuz:g}, Cwz = {t.Cwz:g}"
                                       if any((t.Cuy, t.Cwy, t.Cuz, t.Cwz)) else
                                       "none (the gusts fully coherent along the deck, as on a section)")]
    if wind.coefficients is None:
        lines.append("  static coefficients: none (flutterlab buffeting then needs --coefficients TABLE.csv)")
    else:
        lines.append(f"  static coefficients ({wind.coefficients.source}): {wind.coefficients.summary()}")
    return lines


def _check_coefficients(path) -> list[str]:
    from ..wind.coefficients import read_coefficient_table  # scipy.interpolate: only for such a table

    table = read_coefficient_table(path)
    alpha = table.incidence
    lines = [f"{path}: static-coefficient table (CD, CL, CM against incidence), {alpha.size} incidences from "
             f"{alpha[0]:g} to {alpha[-1]:g} deg"]
    size = [f"{name} = {getattr(table, name):g} m" for name in ("B", "D") if getattr(table, name) is not None]
    absent = [name for name in ("B", "D") if getattr(table, name) is None]
    lines.append(f"  deck: {', '.join(size) or 'no width or depth'}"
                 + (f" ({' and '.join(absent)} not in the file: a wind file's coefficients entry gives them)"
                    if absent else ""))
    if alpha[0] <= 0 <= alpha[-1]:
        (CD, CL, CM), (dCD, dCL, dCM) = table.interpolated(0.0)
        lines.append(f"  at 0 deg: CD = {CD:.4g}, CL = {CL:.4g}, CM = {CM:.4g}, dCD = {dCD:.4g}, dCL = {dCL:.4g}, "
                     f"dCM = {dCM:.4g} per rad")
    return lines


#: Natural modes a model's check lists.
CHECK_MODES = 8


#: A deck's mean wind more than this many degrees off the normal to one of its elements, or inclined to
#: the element's horizontal, is said so where the model is described (a deck curved in plan meets one wind
#: at a skew of up to half its arc's angle, which is said too).
WIND_ANGLE_NOTED = 1.0


#: What :func:`wind_angle_notes` says of each angle: its column, the angle, and what the analysis makes of it.
_WIND_ANGLE_NOTES = (
    ("skew_deg", "up to {angle:.3g} degrees off the normal to the deck",
     "each element takes the wind's direction normal to it at the full speed U, so the speeds are those of the "
     "wind's normal component (by the cosine rule, a wind skewed by beta reaches them at U / cos beta)"),
    ("inclination_deg", "inclined up to {angle:.3g} degrees to the deck's horizontal, normal to its 'up'",
     "lift and drag act normal to and along the wind, as if the section were at that incidence: give a "
     "horizontal wind, and the incidence through the derivative table"),
)


def wind_angle_notes(model) -> list[str]:
    """Lines for the decks whose mean wind is skewed to their elements or inclined to their horizontal
    (:meth:`flutterlab.fem.Assembly.wind_angles`), with what the analysis makes of it."""
    angles = flutterlab.assemble(model).wind_angles()
    lines = []
    for k, deck in enumerate(model.decks):
        rows = angles[angles["deck"] == k]
        for column, what, consequence in _WIND_ANGLE_NOTES if len(rows) else ():
            worst = rows.loc[rows[column].idxmax()]
            if worst[column] > WIND_ANGLE_NOTED:
                lines.append(f"wind of deck {deck.name or k}: {what.format(angle=worst[column])} (element "
                             f"{int(worst['element'])}); {consequence}")
    return lines


def _check_model(path, missing="error", extrapolate="raise") -> list[str]:
    model = flutterlab.read_model(path, missing=missing, extrapolate=extrapolate)
    asm = flutterlab.assemble(model)
    lines = [f"{path}: flutterlab model, {len(model.nodes)} nodes, {len(model.beams)} beams, "
             f"{len(model.cables)} cables, {len(model.rigid_links)} rigid links, {len(model.masses)} point masses, "
             f"{len(model.supports)} supported nodes; {asm.n} free DOFs"]
    for k, deck in enumerate(model.decks):
        lines.append(f"  deck {deck.name or k}: B = {deck.B:g} m, derivatives {deck.source or '(none)'}")
    lines += ["  " + line for line in wind_angle_notes(model)]

    massive = int((asm.M.diagonal() > 0).sum())
    if massive == 0:
        raise FlutterlabError(f"none of its {asm.n} DOFs has mass, so it has no natural modes and no flutter "
                              "analysis: give its sections a mass per length, or add point masses")
    if massive < asm.n:
        try:
            asm.check_mass("flutter --model")
        except FlutterlabError as error:
            lines.append(f"  {error} (its natural modes, below, have mass)")
    if massive:
        modes = flutterlab.modal(model, min(CHECK_MODES, massive))
        table = modes.table[["label", "omega", "f_Hz"]].rename(columns=CSV_UNITS)
        lines.append(f"  the {len(modes)} lowest natural modes:")
        lines += ["  " + line for line in table.to_string(float_format=lambda v: f"{v:.5g}").splitlines()]
    return lines
