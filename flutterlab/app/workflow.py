"""A flutter run from files: what ``flutterlab flutter``, ``flutterlab report`` and the report template share.

The inputs are one structure -- modes sampled at deck nodes (``modes_file``), a section
model (``section_file``) or a flutterlab finite-element model (``model_file``, direct
analysis) -- and, for modes and section models, a derivative table (``derivatives_file``;
a model's decks name their own, which ``derivatives_file`` then replaces).

Air density and damping: ``None`` means the structure's own (``"rho"`` and
``"damping_ratio"`` of a modes or section file, see :func:`flutterlab.flutter.multimode`),
else 1.25 kg/m^3 and 0; a finite-element model file carries neither.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _validate
from ..errors import AnalysisInputError, ModelError, ModeSelectionError, WindDataError
from ..defaults import (AIR_DENSITY, CONTINUATIONS, DAMPING_RATIO, MODEL_BUFFETING_MODES, PEAK_DURATION,
                        SUBDIVISIONS)
from ..derivatives import FlutterDerivatives
from ..fem import assemble, modal, read_model
from ..flutter.direct import direct, rayleigh_modal_ratios
from ..flutter.inputs import decks_have_derivatives
from ..flutter.multimode import multimode
from ..flutter.onset import UNRESOLVED_ONSET
from ..flutter.result import limiting_branch, partial_search
from ..modes import Modes
from .check import CSV_UNITS, wind_angle_notes  # shared with `flutterlab check`

# The buffeting run's modules (flutterlab.buffeting, flutterlab.wind, and the p-k's flutterlab.flutter.pk)
# are imported inside the functions that use them: `flutterlab flutter` needs none of them, and they
# brought scipy.interpolate, about 0.1 s of its 3.5 s on the three-span bridge (issue 23).

#: Air density and damping ratio of a direct analysis when the caller gives none.
MODEL_DEFAULTS = {"rho": AIR_DENSITY, "damping": DAMPING_RATIO}

#: A structural mode "participates" when its mass-weighted share of the critical
#: eigenvector is at least this (the largest is 1).
PARTICIPATION_THRESHOLD = 0.1
#: The report's participation table lists the modes whose mass-weighted share is at least this: the
#: phase of a share of 1e-6 is that of round-off in a direct analysis, and a 30-mode table of zeros hides
#: the two or three that flutter (participation.csv, with --out, has every mode).
PARTICIPATION_LISTED = 1e-3


def listed_participation(participation):
    """``(rows, left_out)``: the participation table by decreasing mass-weighted share, its rows of at
    least PARTICIPATION_LISTED, and a sentence on the others ("" where there are none)."""
    ordered = participation.sort_values("mass_weighted", ascending=False)
    listed = ordered[ordered["mass_weighted"] >= PARTICIPATION_LISTED]
    left = len(ordered) - len(listed)
    return listed, ("" if left == 0 else
                    f"{left} more mode{'s' if left > 1 else ''} below {PARTICIPATION_LISTED:g} of the largest "
                    "mass-weighted share (every mode in participation.csv, written by --out DIR)")


@dataclass
class Inputs:
    """What was read: ``kind`` ("modes", "section" or "model"), the structure, the derivatives."""

    kind: str
    path: Path
    derivatives: object = None
    derivatives_path: Path | None = None
    modes: object = None          # Modes (for a model: its natural modes, names of the branches)
    model: object = None          # flutterlab.fem.Model for kind "model"
    notes: list = field(default_factory=list)
    # a model's MODEL_BUFFETING_MODES lowest modes, computed once for its p-k and its buffeting (model_modes)
    modal: object = field(default=None, repr=False)


def parse_use(text, labels=None):
    """``"V-S-1,T-S-1"`` or ``"1,2,3"`` (labels, or mode numbers from 1 as ``flutterlab check`` and the
    console print them) -> a selection for :meth:`flutterlab.modes.Modes.select` (labels, or 0-based
    indices: Python's); empty or None -> None (all).  A list is the Python API's, passed on as it is.
    ``labels``: the modes' labels, when known: a number beyond them is refused in the text's terms, and
    so is a number that is also another mode's label (which of the two is meant, nobody can tell)."""
    if text is None or (isinstance(text, str) and not text.strip()):
        return None
    if not isinstance(text, str):
        return list(text)
    items = [item.strip() for item in text.split(",") if item.strip()]
    labels = None if labels is None else list(labels)
    count = None if labels is None else len(labels)
    selection = []
    for item in items:
        if not item.lstrip("-").isdigit():
            selection.append(item)
        elif int(item) < 1:
            raise ModeSelectionError(f"mode selection {text!r}: {item} is no mode number; modes are numbered "
                                     "from 1, as `flutterlab check` prints them (or give their labels)")
        elif labels is not None and item in labels and labels.index(item) != int(item) - 1:
            raise ModeSelectionError(
                f"mode selection {text!r}: {item} is mode number {item} (label {labels[int(item) - 1]!r}) and the "
                f"label of mode {labels.index(item) + 1}: with labels that are numbers, a selection cannot say "
                "which is meant; give the modes other labels in the file (e.g. 'M1', 'M2', ...)"
                if int(item) <= len(labels) else
                f"mode selection {text!r}: {item} is the label of mode {labels.index(item) + 1} but no mode number "
                f"(there are {len(labels)}): with labels that are numbers, give the modes other labels in the file")
        elif count is not None and int(item) > count:
            raise ModeSelectionError(f"mode selection {text!r}: {item} is no mode number; there are {count} modes, "
                                     f"numbered 1 to {count} as `flutterlab check` prints them (or give their labels)")
        else:
            selection.append(int(item) - 1)
    return selection


def parse_damping(text):
    """``"0.003"`` -> 0.003, ``"0.003,0.005"`` -> [0.003, 0.005], None/"" -> None."""
    if text is None or isinstance(text, (int, float, list, tuple)):
        return text
    if not text.strip():
        return None
    try:  # a percentage ("3%") is passed on as text, which the solvers read as such
        values = [item.strip() if item.strip().endswith("%") else float(item) for item in text.split(",")]
    except ValueError:
        raise AnalysisInputError(f"damping {text!r}: give a ratio or comma-separated ratios, one per mode") from None
    return values[0] if len(values) == 1 else values


def _derivatives(path, missing="error", extrapolate="raise"):

    if path is None:
        return None
    return FlutterDerivatives.from_csv(path, missing=missing, extrapolate=extrapolate)


def parse_K(text):
    """``"0.2,2.5"`` or ``"0.2,2.5,60"`` (K_min, K_max and the number of points, geometric; 41 by
    default) -> the grid; None or "" -> None (the solver's own default grid)."""

    if text is None or (isinstance(text, str) and not text.strip()):
        return None
    if not isinstance(text, str):
        return np.asarray(text, dtype=float)
    try:
        values = [float(item) for item in text.split(",")]
    except ValueError:
        values = []
    count = int(values[2]) if len(values) == 3 and float(values[2]).is_integer() else None
    if len(values) not in (2, 3) or (len(values) == 3 and (count is None or count < 2)) or \
            not (0 < values[0] < values[1] and np.isfinite(values[1])):
        raise AnalysisInputError(f"K {text!r}: give K_MIN,K_MAX or K_MIN,K_MAX,N with 0 < K_MIN < K_MAX and N >= 2 "
                                 "(reduced frequencies K = B omega / U, geometric grid)")
    return np.geomspace(values[0], values[1], count or DEFAULT_K_POINTS)


#: Points of a K grid given by its range only.
DEFAULT_K_POINTS = 41


def read_inputs(modes_file=None, section_file=None, model_file=None, derivatives_file=None,
                n_modes: int | None = None, missing="error", extrapolate="raise") -> Inputs:
    """Read exactly one structure and its derivatives; errors name the file.

    For a model, ``n_modes`` natural modes are computed into ``Inputs.modes`` (for a
    table of them); by default none, since the direct analysis computes its own.
    ``missing`` and ``extrapolate`` are those of :meth:`FlutterDerivatives.from_csv`: absent
    derivative columns refused or taken as zero, and the rule beyond the measured K.
    """
    given = {kind: value for kind, value in (("modes", modes_file), ("section", section_file),
                                              ("model", model_file)) if value}
    if len(given) != 1:
        raise AnalysisInputError("give exactly one structure: a modes file, a section file or a model file"
                                 + (f" (got {', '.join(given)})" if given else ""))
    (kind, path), = given.items()
    path = Path(path)
    derivatives = _derivatives(derivatives_file, missing, extrapolate)
    dpath = Path(derivatives_file) if derivatives_file else None
    if kind == "model":

        # the table rules reach the decks' own tables too, when no --derivatives replaces them
        model = read_model(path, missing=missing, extrapolate=extrapolate)
        inputs = Inputs(kind, path, derivatives, dpath, model=model)
        if derivatives is not None:
            for deck in model.decks:
                deck.derivatives, deck.source = derivatives, str(dpath)
            model._changed()
            inputs.notes.append(f"the derivatives of {dpath} replace those the model's decks name")
        if n_modes:
            with _naming_the_file(path):
                massive = int((assemble(model).M.diagonal() > 0).sum())
                inputs.modes = modal(model, min(n_modes, massive))
        return inputs
    if derivatives is None:
        raise AnalysisInputError(f"{path}: a {kind} file needs a derivative table (--derivatives FILE.csv)")

    read = Modes.from_json if kind == "modes" else Modes.section_from_json
    return Inputs(kind, path, derivatives, dpath, modes=read(path, derivatives))


def parse_cluster(cluster, workers, kind="model"):
    """``(client, n_workers, description)`` for :func:`direct` from the command line's ``--cluster``
    (None, ``"local"`` or a scheduler address) and ``--workers``; ``kind`` the inputs' (a cluster solves
    a model's sweep only)."""
    if cluster is not None and kind != "model":
        raise AnalysisInputError("--cluster applies to the direct analysis of a model (--model); modes and "
                                 "section files are solved here, in a fraction of a second")
    if cluster is None:
        if workers is not None:
            raise AnalysisInputError("--workers sets the worker processes of --cluster local: give --cluster local too")
        return None, None, None
    if cluster == "local":
        if workers is not None and workers < 1:
            raise AnalysisInputError(f"--workers must be at least 1, got {workers}")
        return "local", workers, f"a LocalCluster of {workers} worker processes" if workers else \
            "a LocalCluster of worker processes, one per core"
    if "://" not in cluster:
        raise AnalysisInputError(f"--cluster is 'local' or a Dask scheduler's address such as tcp://host:8786, "
                                 f"got {cluster!r}")
    if workers is not None:
        raise AnalysisInputError("--workers applies to --cluster local; a scheduler's cluster has the workers it has")
    return cluster, None, f"the Dask scheduler at {cluster}"


@contextmanager
def _naming_the_file(path):
    """A ModelError found in assembling a model (a mechanism, a deck's wind or axis) names its file."""
    try:
        yield
    except ModelError as error:
        if path is not None and str(path) not in str(error):
            error.args = (f"{path}: {error}",)
        raise


def analyse(inputs: Inputs, use=None, rho=None, damping=None, n_branches: int = 30, K=None, progress=True,
            cluster=None, workers=None):
    """The flutter analysis of ``inputs``: :func:`multimode` over ``use`` or, for a model, :func:`direct`;
    ``K`` a grid of reduced frequencies (or its text, :func:`parse_K`), None for the solver's own;
    ``progress``: the direct sweep's bar on a terminal for a run of a few seconds (False: none);
    ``cluster``, ``workers``: where a model's sweep is solved (:func:`parse_cluster`; None: here)."""
    # from the submodules: once `flutterlab.flutter.direct` is imported as a module, the package's
    # lazy attribute `direct` is that module, not the function

    use = parse_use(use, inputs.modes.labels if inputs.kind != "model" else None)
    damping, K = parse_damping(damping), parse_K(K)
    client, n_workers, where = parse_cluster(cluster, workers, inputs.kind)
    if inputs.kind != "model":
        return multimode(inputs.modes, use=use, rho=rho, damping=damping, K=K)
    if use is not None:
        raise AnalysisInputError("a mode selection applies to modes and section files, not to a direct analysis "
                                 "of a model (every DOF takes part)")
    _one_ratio(damping)
    context = {}
    for name, value in (("rho", rho), ("damping", damping)):
        context[name] = MODEL_DEFAULTS[name] if value is None else value
        context[f"{name}_source"] = "default" if value is None else "caller"
    with _naming_the_file(inputs.path):
        result = direct(inputs.model, rho=context["rho"], damping=context["damping"], n_branches=n_branches, K=K,
                        progress=progress, client=client, n_workers=n_workers)
    if where is not None:
        context["cluster"] = where
    result.inputs = context
    return result


def participating(result, threshold: float = PARTICIPATION_THRESHOLD):
    """The participation rows whose mass-weighted share reaches ``threshold``, largest first."""
    table = result.participation
    if not len(table):
        return table
    return table[table["mass_weighted"] >= threshold].sort_values("mass_weighted", ascending=False)


def _value(value) -> str:
    if isinstance(value, str) or not hasattr(value, "__len__"):
        return f"{value:g}" if isinstance(value, (int, float)) else str(value)
    return ", ".join(_value(v) for v in value)


def describe_inputs(inputs: Inputs, result=None, modes=None) -> list[str]:
    """Plain lines: what was read and which rho and damping were used; ``modes``: the modes a modal analysis
    of a model combined (else the model's is a direct analysis)."""
    lines = []
    if inputs.kind == "model":
        m = inputs.model
        analysis = "direct analysis" if modes is None else \
            f"its {len(modes)} lowest natural modes ({_labels(modes.labels)})"
        lines.append(f"model {inputs.path}: {len(m.nodes)} nodes, {len(m.elements)} elements, "
                     f"{len(m.decks)} deck(s); {analysis}")
        lines += wind_angle_notes(m)
    else:
        what = "section model" if inputs.kind == "section" else "modes"
        lines.append(f"{what} {inputs.path}: {len(inputs.modes)} modes ({', '.join(inputs.modes.labels)}), "
                     f"B = {inputs.modes.B_ref:g} m")
    for source, table, to_analysis in derivative_tables(inputs):
        if not table.is_analytic:
            lo, hi = table.K_range
            lines.append(f"derivatives {source}: measured K = {lo:.4g}..{hi:.4g}"
                         + (f" (K of the analysis: {lo * to_analysis:.4g}..{hi * to_analysis:.4g})"
                            if to_analysis != 1 else "")
                         + ("" if table.extrapolate == "raise" else f"; beyond it: {table.extrapolate} rule")
                         + (f"; not in the table, taken as zero (--missing zero): {', '.join(table.absent)}"
                            if table.absent else ""))
        else:  # analytic (a model's "theodorsen" deck): nothing measured, nothing extrapolated
            lines.append(f"derivatives {source}")
    lines += inputs.notes
    if result is not None and result.inputs:
        for name, unit in (("rho", " kg/m^3"), ("damping", "")):
            if name in result.inputs:
                label = "air density rho" if name == "rho" else "damping ratio"
                lines.append(f"{label} = {_value(result.inputs[name])}{unit} ({result.inputs[name + '_source']})")
    if result is not None and len(result.modal_damping):
        lines.append(_damping_line(result))
    if result is not None and result.inputs and "cluster" in result.inputs:
        lines.append(f"K sweep solved on {result.inputs['cluster']}")
    return lines


def derivative_tables(inputs: Inputs) -> list[tuple[str, object, float]]:
    """``(source, FlutterDerivatives, to_analysis)`` of each table the analysis uses: the one read with
    modes or a section; for a model, each deck's (a --derivatives file has replaced them all), once per
    deck width.  ``to_analysis`` turns the table's K into the analysis' (a deck's K is on its own width,
    the analysis' on the first deck's: K_analysis = K_deck B_ref / B_deck)."""
    if inputs.kind != "model":
        return [] if inputs.derivatives is None else [(str(inputs.derivatives_path), inputs.derivatives, 1.0)]
    decks = [deck for deck in inputs.model.decks if deck.derivatives is not None]
    if not decks:
        return []
    B_ref = inputs.model.decks[0].B
    seen, tables = set(), []
    for deck in decks:
        # decks that name one file (or "theodorsen") hold one table each, read alike: list it once
        key = (deck.source or id(deck.derivatives), deck.B)
        if key not in seen:
            seen.add(key)
            tables.append((deck.source or deck.name or "deck", deck.derivatives, B_ref / deck.B))
    return tables


def extrapolated_search(inputs: Inputs, result) -> list[str]:
    """Lines for a search with no critical state that reached beyond a table's measured K (by its
    --extrapolate rule): "no flutter" there rests on derivatives nobody measured, over that share of it."""
    lo_K, hi_K = result.K_searched
    lines = []
    for source, table, to_analysis in derivative_tables(inputs):
        if table.is_analytic or table.extrapolate == "raise":
            continue
        lo, hi = (to_analysis * k for k in table.K_range)
        inside = max(0.0, np.log(min(hi, hi_K) / max(lo, lo_K))) if min(hi, hi_K) > max(lo, lo_K) else 0.0
        share = 1.0 - inside / np.log(hi_K / lo_K) if hi_K > lo_K else 0.0
        if share > 1e-9:
            lines.append(f"  the K searched, {lo_K:.4g} to {hi_K:.4g}, reach beyond the measured K of {source} "
                         f"({lo:.4g} to {hi:.4g}):\n  {100 * share:.0f} % of that range (in log K) rests on "
                         f"derivatives extrapolated by the {table.extrapolate} rule, which nobody measured")
    return lines


def extrapolated_at_critical(inputs: Inputs, result) -> str | None:
    """A sentence when the critical state lies where a derivative table was extrapolated (beyond its
    measured K, by the --extrapolate rule): the speed then rests on derivatives nobody measured."""
    c = result.critical
    if c is None:
        return None
    outside = []
    for source, table, to_analysis in derivative_tables(inputs):
        if table.is_analytic:
            continue
        lo, hi = (to_analysis * k for k in table.K_range)
        if not lo * (1 - 1e-9) <= c.K <= hi * (1 + 1e-9):
            outside.append(f"{source} (measured K = {lo:.4g}..{hi:.4g}, {table.extrapolate} rule beyond)")
    if not outside:
        return None
    return (f"the critical K = {c.K:.4f} lies outside the measured range of the flutter derivatives of "
            f"{'; '.join(outside)}: the critical state rests on extrapolated derivatives, which a table "
            "measured at that K would have to confirm")


#: Modes whose damping ratio the console lists (the table in result.modal_damping has them all).
DAMPING_SHOWN = 8


def _damping_line(result) -> str:
    """The damping each mode actually gets, in percent: the Rayleigh ratios of a direct analysis
    differ from the one ratio given everywhere but at the two modes they are fitted to."""
    table = result.modal_damping
    shown = table.head(DAMPING_SHOWN)
    items = ", ".join(f"{row.mode} {row.label} {100 * row.damping_ratio:.3g} %" for row in shown.itertuples())
    more = f", ... ({len(table)} modes)" if len(table) > len(shown) else ""
    what = "Rayleigh damping, per mode" if result.method == "direct" else "damping ratio per mode"
    return f"{what}: {items}{more}"


def verdict(result, inputs: Inputs | None = None) -> str:
    """The answer first, in one sentence of Markdown: the flutter speed, frequency and mode, or up to
    which speed no branch was found to flutter (every branch searched that far); with ``inputs``, a
    critical state on extrapolated derivatives says so (:func:`extrapolated_at_critical`)."""
    answer = _verdict(result)
    caveat = None if inputs is None else extrapolated_at_critical(inputs, result)
    return answer if caveat is None else f"{answer} **Caveat**: {caveat}."


def _verdict(result) -> str:
    c = result.critical
    jumps = result.onsets[result.onsets["kind"] == UNRESOLVED_ONSET] if len(result.onsets) else result.onsets
    if len(jumps) and (c is None or jumps["U"].min() < c.U):
        jump = jumps.loc[jumps["U"].idxmin()]
        unresolved = (f"at about {jump['U']:.1f} m/s the branch of {mode_name(result, jump['mode'])} passes to an "
                      "unstable root that it does not continue: no onset is resolved there (see the onsets)")
        if c is None:
            return f"**No onset resolved, but a root is unstable**: {unresolved}."
        return (f"**Flutter at U = {c.U:.2f} m/s**, f = {c.frequency_hz:.4f} Hz (omega = {c.omega:.4f} rad/s, "
                f"K = {c.K:.4f}), on the branch of {mode_name(result, c.mode)}; below it, {unresolved}.")
    if c is not None:
        return (f"**Flutter at U = {c.U:.2f} m/s**, f = {c.frequency_hz:.4f} Hz (omega = {c.omega:.4f} rad/s, "
                f"K = {c.K:.4f}), on the branch of {mode_name(result, c.mode)}.")

    limiting = limiting_branch(result.searched)
    if limiting is not None:
        return (f"**No flutter found up to {limiting['U_max']:.1f} m/s**, the highest speed at which every branch "
                f"was searched ({mode_name(result, limiting['mode'])} reaches no further); "
                "above it flutter is not excluded.")
    return f"**No flutter found**: {result.message}"


def message_markdown(message: str) -> str:
    """A solver's message as Markdown paragraphs: its parts (ending in ";" at a line's end) one
    paragraph each, the lines it is wrapped into for a console joined again."""
    parts = message.split(";\n")
    return "\n\n".join(" ".join(part.split()) + (";" if k < len(parts) - 1 else "") for k, part in enumerate(parts))


def mode_name(result, label) -> str:
    """A branch as a user reads it: the number (from 1) and label of the mode it continues,
    ``"mode 9 (T-S-1)"``, the numbers those of ``check`` and of the modes file."""
    numbers = result.mode_numbers
    return f"mode {int(numbers[label])} ({label})" if label in numbers else str(label)


def describe_result(result, max_onsets: int = 6, inputs: Inputs | None = None) -> list[str]:
    """Plain lines: the critical state (or the solver's message), the participating modes, the onsets;
    with ``inputs``, whether the critical state rests on extrapolated derivatives."""
    c = result.critical
    unresolved = len(result.onsets) and (result.onsets["kind"] == UNRESOLVED_ONSET).any()
    if c is None and not unresolved:
        lines = [f"no flutter: {result.message}"]
        if inputs is not None and partial_search(result.searched) and any(
                not table.is_analytic and table.extrapolate == "raise" for _, table, _ in derivative_tables(inputs)):
            lines.append("  on the command line, --extrapolate hold (or linear) with --K KMIN,KMAX reaching lower K\n"
                         "  searches higher, on extrapolated derivatives")
        elif inputs is not None and partial_search(result.searched):
            policies = sorted({table.extrapolate for _, table, _ in derivative_tables(inputs) if not table.is_analytic})
            if policies:
                lines.append(f"  the derivatives are extrapolated already (--extrapolate {', '.join(policies)}): on the "
                             "command line, only --K KMIN,KMAX\n  reaching lower K searches higher")
        if inputs is not None:
            lines += extrapolated_search(inputs, result)
        return lines
    if c is None:
        lines = [f"no onset resolved: {result.message.partition('note:')[0].rstrip().rstrip(';')}"]
    else:
        lines = [
            f"critical: U = {c.U:.4f} m/s, omega = {c.omega:.4f} rad/s (f = {c.frequency_hz:.4f} Hz), "
            f"K = {c.K:.4f}, on the branch of {mode_name(result, c.mode)}",
            f"  interpolated linearly between the two K around the sign change: U = {c.U_interp:.4f} m/s, "
            f"omega = {c.omega_interp:.4f} rad/s",
        ]
        caveat = None if inputs is None else extrapolated_at_critical(inputs, result)
        if caveat is not None:
            lines.append(f"  caution: {caveat}")
    modes = participating(result) if c is not None else []
    if len(modes):
        shares = ", ".join(f"{row.mode} {row.label} {row.mass_weighted:.2f}" for row in modes.itertuples())
        lines.append(f"participating modes (modal amplitude in the flutter motion, the largest = 1; "
                     f">= {PARTICIPATION_THRESHOLD:g}): {shares}")
    onsets = result.onsets
    if len(onsets):
        lines.append("changes of sign of the damping:")
        width = max(16, int(onsets["kind"].head(max_onsets).str.len().max()))
        for row in onsets.head(max_onsets).itertuples():
            lines.append(f"  {row.kind:<{width}} U = {row.U:9.4f} m/s  omega = {row.omega:8.4f} rad/s  K = {row.K:.4f}  "
                         f"{mode_name(result, row.mode)}")
        if len(onsets) > max_onsets:
            lines.append(f"  ... and {len(onsets) - max_onsets} more, up to U = {onsets['U'].max():.4g} m/s "
                         "(all of them in onsets.csv, written by --out DIR)")
    if "note:" in result.message:
        lines.append(result.message[result.message.index("note:"):])
    return lines


#: How the report's in-wind table reads (shown with it, where the p-k ran).
PK_TABLE_READING = (
    "Each branch has p-k roots only where its frequency gives a K inside the derivative table. A branch "
    "with a high frequency leaves the table at low speed, and one with a low frequency at high speed. "
    "Beyond that the root is \"outside the table\", not unconverged. A branch that the air damps beyond "
    "critical has no oscillatory p-k root, and is marked \"overdamped\". The last three columns show where "
    "the p-k and K-sweep damping ratios differ most.")

#: What the report says about the p-k damping beside the K sweep's (its in-wind section).
PK_AND_K_SWEEP = (
    "The two methods solve the same equations with the self-excited forces written differently. The K "
    "sweep multiplies them by lambda^2, as a complex added mass; the p-k puts Scanlan's velocity "
    "derivatives on the velocity and his displacement derivatives on the displacement. Where the "
    "damping is zero (lambda = i omega) the two are the same equation, so the onsets agree. Away from "
    "it the damping differs by a term of the order of the damping ratio times the aerodynamic forces "
    "relative to the inertia: a few per cent of the damping for a lightly damped torsional branch, but "
    "up to a factor of two for a heave branch that the air damps heavily: for one mode the K sweep's "
    "damping ratio, sin(arg(1 + A/m) / 2), cannot exceed sin 45 deg = 0.71, while the p-k's grows "
    "until the branch is overdamped. The p-k damping is the one "
    "to compare with a free-decay test. The K sweep's damping away from zero is only an indicator of "
    "the trend.")


#: What the report's p-k of a finite-element model is (after PK_AND_K_SWEEP).
MODEL_PK = (
    f"For a finite-element model the p-k combines its {MODEL_BUFFETING_MODES} lowest natural modes, each with the "
    "damping ratio of its Rayleigh damping, while the K sweep solves every DOF: their onsets differ also by what "
    "those modes leave out (`in_wind_direct` follows the full model, at the cost of many full-order eigen-solves).")


def in_wind_modes(inputs: Inputs, result):
    """``(modes, damping)`` of the report's p-k analysis of ``inputs`` beside the flutter analysis ``result``:
    the modes or section read and ``result``'s damping; for a finite-element model its
    MODEL_BUFFETING_MODES lowest modes (:func:`model_modes`) with the ratios of its Rayleigh damping
    (:func:`modal_damping`), as its buffeting."""
    if inputs.kind != "model":
        return inputs.modes, result.inputs["damping"]
    modes = model_modes(inputs)
    return modes, modal_damping(inputs, modes, result.inputs["damping"])


def in_wind_summary(table, result=None):
    """Per p-k branch (:func:`flutterlab.flutter.pk.searched`): the speeds at which it has a p-k root
    and how many roots had each outcome; with a K sweep ``result``, where the two damping ratios
    differ most over the speeds both have, and by how much (:data:`PK_AND_K_SWEEP` says why)."""
    from ..flutter.pk import searched as pk_searched

    frame = pk_searched(table)
    if result is not None:
        largest = []
        for row in frame.itertuples():
            pk = table[(table["branch"] == row.branch) & table["converged"]].sort_values("U")
            sweep = result.branches[result.branches["mode"] == row.mode].sort_values("U")
            inside = pk[(pk["U"] >= sweep["U"].min()) & (pk["U"] <= sweep["U"].max())] if len(sweep) else pk.iloc[:0]
            if not len(inside):
                largest.append((np.nan, np.nan, np.nan))
                continue
            zeta_k = np.interp(inside["U"], sweep["U"], sweep["damping_ratio"])
            j = int(np.argmax(np.abs(inside["damping_ratio"].to_numpy() - zeta_k)))
            largest.append((float(inside["U"].iloc[j]), float(inside["damping_ratio"].iloc[j]), float(zeta_k[j])))
        frame["largest difference at U (m/s)"] = [v[0] for v in largest]
        frame["zeta p-k there (-)"] = [v[1] for v in largest]
        frame["zeta K sweep there (-)"] = [v[2] for v in largest]
    return frame.rename(columns={"U_min": "p-k roots from U (m/s)", "U_max": "to U (m/s)"}).drop(columns="branch")


def onsets_table(result):
    """The onsets as the report shows them: each on the branch of its mode, by the mode's number from 1
    (``mode``, as the console and ``check`` number it) and its ``label``, without the branches' internal
    0-based index, and the units in the headers (:data:`CSV_UNITS`)."""
    numbers = result.mode_numbers
    table = result.onsets.drop(columns="branch", errors="ignore").rename(columns={"mode": "label"})
    table.insert(0, "mode", [numbers.get(label, "") for label in table["label"]])
    return table.rename(columns=CSV_UNITS)


def write_outputs(result, directory) -> list[Path]:
    """``branches.csv``, ``onsets.csv``, ``participation.csv`` and the V-g figure ``v-g.png`` in ``directory``;
    the tables' headers carry their units (:data:`CSV_UNITS`)."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in (("branches", result.branches), ("onsets", result.onsets),
                        ("participation", result.participation)):
        path = directory / f"{name}.csv"
        if "branch" in table.columns:  # the branch's mode by its number from 1, as the console names it
            numbers = result.mode_numbers
            table = table.assign(mode_number=[numbers.get(label, "") for label in table["mode"]])
        table.rename(columns=CSV_UNITS).to_csv(path, index=False)
        written.append(path)
    figure = result.plot()
    path = directory / "v-g.png"
    figure.savefig(path, dpi=130)
    written.append(path)
    return written


# --- buffeting (issue 21): a wind file, the response at chosen nodes, the design summary ------------------

#: Units of the buffeting tables' columns (rms.csv, mean.csv), in their headers.
BUFFETING_UNITS = {"U": "U (m/s)", "node": "node", "x": "x (m)", "s": "s (m)", "p": "p (m)", "h": "h (m)", "alpha": "alpha (rad)"}
#: ... and of the expected extremes (``BuffetingResult.peak``): the largest and smallest of each DOF and its
#: peak factor.
PEAK_UNITS = {**{key: BUFFETING_UNITS[key] for key in ("U", "node", "x", "s")},
              **{f"{dof}_{end}": f"{dof} {end} ({unit})" for dof, unit in (("p", "m"), ("h", "m"), ("alpha", "rad"))
                 for end in ("max", "min")},
              **{f"g_{dof}": f"g {dof} (-)" for dof in ("p", "h", "alpha")}}


def read_wind_inputs(wind_file, coefficients_file=None, incidence=0.0, B=None):
    """The wind of a buffeting run: ``wind_file`` (:func:`flutterlab.wind.read_wind`) and, when given,
    the coefficient table ``coefficients_file`` at ``incidence`` (degrees), which replaces the wind
    file's coefficients (its B defaults to ``B``, the deck width of the structure, when the table does
    not give it)."""
    from ..wind import StaticCoefficients, Wind, read_wind

    if not wind_file:
        raise WindDataError("buffeting needs a wind file (--wind wind.json: turbulence, see data/README.md)")
    wind = read_wind(wind_file)
    if coefficients_file:
        try:
            coefficients = StaticCoefficients.from_csv(coefficients_file, incidence=incidence)
        except WindDataError as error:
            if B is None or "no deck width B" not in str(error):
                raise
            coefficients = StaticCoefficients.from_csv(coefficients_file, incidence=incidence, B=B)
        wind = Wind(wind.turbulence, coefficients, wind.admittance, wind.path)
    if wind.coefficients is None:
        raise WindDataError(f"{wind.path}: no 'coefficients', and no --coefficients table given: the buffeting "
                            "and mean loads need the static coefficients")
    return wind


def buffeting_inputs(inputs: Inputs, wind, continuation="quasi-steady", held=False) -> object:
    """The modes of ``inputs`` with the derivatives a buffeting run needs at every frequency.

    ``continuation="quasi-steady"``: beyond the table's largest reduced velocity (K below its range)
    every measured column continues as the quasi-steady derivatives of the wind's static coefficients
    (:meth:`FlutterDerivatives.extended_by`), the benchmark's practice; ``"none"``: the table's own
    extrapolation rule (``--extrapolate``).  ``held``: a table that refuses K beyond its range holds its
    end values there instead (the report's rule at high K).  A finite-element model's modes are its
    MODEL_BUFFETING_MODES lowest (:func:`model_modes`, unless ``inputs.modes`` has them), each deck's
    derivatives treated so."""
    _validate.choice(continuation, CONTINUATIONS, "continuation", AnalysisInputError, "buffeting")
    quasi_steady = FlutterDerivatives.quasi_steady(wind.coefficients) if continuation == "quasi-steady" else None

    def extended(derivatives):
        if derivatives.is_analytic:
            return derivatives
        if held and derivatives.extrapolate == "raise":
            derivatives = derivatives.with_extrapolation("hold")
        return derivatives if quasi_steady is None else derivatives.extended_by(quasi_steady, ends="low_K")

    if inputs.kind == "model":
        modes = model_modes(inputs)
        return modes.with_derivatives([extended(term.derivatives) for term in modes.aero_terms()])
    return inputs.modes.with_derivatives(extended(inputs.derivatives))


def model_modes(inputs: Inputs):
    """A finite-element model's MODEL_BUFFETING_MODES lowest natural modes (as many as it has DOFs with
    mass) for a modal analysis: ``inputs.modes`` when they are those (the report reads fewer, to name them),
    kept in ``inputs.modal``: the report's p-k and its buffeting share one eigen-solve."""
    if inputs.modal is None:
        with _naming_the_file(inputs.path):
            decks_have_derivatives(inputs.model)  # a Deck may leave them out, for its natural modes only
            wanted = min(MODEL_BUFFETING_MODES, int((assemble(inputs.model).M.diagonal() > 0).sum()))
            inputs.modal = inputs.modes if inputs.modes is not None and len(inputs.modes) == wanted else \
                modal(inputs.model, wanted)
    return inputs.modal


def modal_damping(inputs: Inputs, modes, damping, use=None):
    """The damping of a modal analysis (buffeting, its design summary) of ``inputs``' ``modes`` (the
    selection ``use`` of them): for a finite-element model the ratios of its direct analysis' Rayleigh
    damping at their frequencies (:func:`flutterlab.flutter.direct.rayleigh_modal_ratios`: ``damping``,
    default MODEL_DEFAULTS, met at the model's modes 1 and 2), so that its buffeting is damped as its
    flutter analysis; else ``damping`` as given."""
    if inputs.kind != "model":
        return damping
    _one_ratio(damping)
    ratio = MODEL_DEFAULTS["damping"] if damping is None else damping
    ratios = rayleigh_modal_ratios(ratio, modes, omega=modes.select(use).omega)
    note = (f"damping: the Rayleigh damping of the model's flutter analysis, {_value(ratio)} at modes 1 and 2 "
            f"({'default' if damping is None else 'caller'})")
    if note not in inputs.notes:
        inputs.notes.append(note)
    return ratios


def _one_ratio(damping):
    """A model's damping is one ratio (its Rayleigh damping's, at modes 1 and 2)."""
    if isinstance(damping, list):
        raise AnalysisInputError(f"damping {_value(damping)}: a model's damping is one ratio, the Rayleigh damping "
                                 "through its first two natural modes (one ratio per mode applies to modes and "
                                 "section files)")


def parse_speeds(values) -> np.ndarray:
    """Wind speeds (m/s) from the command line: positive numbers."""
    speeds = np.asarray([float(v) for v in values], dtype=float)
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds <= 0):
        raise AnalysisInputError(f"-U {' '.join(map(str, values))}: give positive wind speeds in m/s")
    return speeds


def nodes_shown(result, nodes=None) -> list:
    """The deck nodes to print: those asked for (checked), else the one nearest midspan."""
    if not nodes:
        return [result.nodes[result._station(None)]]
    return _deck_nodes_asked(result.nodes, nodes)


def check_nodes(modes, nodes) -> None:
    """``--nodes`` among the deck nodes of ``modes`` (their stations' numbers where they name none, as the
    buffeting result numbers them), before a buffeting run rather than after it."""
    if nodes:
        deck = modes.deck_shapes
        _deck_nodes_asked(deck.node if deck.node is not None else np.arange(len(deck.s)), nodes)


def _deck_nodes_asked(known_nodes, nodes) -> list:
    known = {str(n): n for n in known_nodes}
    chosen = []
    for item in nodes:
        for text in str(item).split(","):
            text = text.strip()
            if not text:
                continue
            if text not in known:
                raise AnalysisInputError(f"--nodes: no deck node {text!r}; the deck nodes are "
                                         f"{', '.join(list(known)[:8])}{' ...' if len(known) > 8 else ''}")
            chosen.append(known[text])
    return chosen


def parse_duration(duration) -> float:
    """The duration of the expected extremes (s) from the command line: a positive number."""
    from ..buffeting.peak import checked_duration  # the buffeting package, loaded only for a buffeting run

    return checked_duration(duration, "--duration")


def extremes_at(result, nodes=None, duration=PEAK_DURATION):
    """The expected extremes over ``duration`` s (``BuffetingResult.peak``: mean +/- g sigma, Davenport's
    peak factor g) at the chosen nodes (:func:`nodes_shown`), one row per node and speed."""
    peak = result.peak(duration)
    return peak[peak["node"].isin(nodes_shown(result, nodes))].reset_index(drop=True)


def describe_buffeting(result, wind, nodes=None, rms=True, duration=PEAK_DURATION) -> list[str]:
    """Plain lines: the wind, the RMS response and the expected extremes over ``duration`` s at the chosen
    nodes per speed (not with ``rms=False``: the report shows them as tables), the convergence."""
    c = wind.coefficients
    lines = [f"wind {wind.path}: {wind.turbulence.summary()}, admittance {result.inputs['admittance']}" + (
                 (f", coherence on {result.inputs['subdivisions']} sub-intervals between deck nodes"
                  if result.inputs["subdivisions"] > 1 else ", coherence at the deck nodes only")
                 if len(result.nodes) > 1 and "subdivisions" in result.inputs else ""),
             f"static coefficients ({c.source or 'wind file'}): {c.summary()}",
             f"air density rho = {_value(result.inputs['rho'])} kg/m^3 ({result.inputs.get('rho_source', '-')}), "
             f"damping ratio = {_value(_one_if_equal(result.inputs['damping']))} "
             f"({result.inputs.get('damping_source', '-')})"]
    critical = result.inputs.get("critical")
    if critical is not None:
        lines.append(f"p-k flutter onset U_f = {critical.U:.4f} m/s ({critical.mode}); divergence speed "
                     f"U_d = {result.inputs['divergence_speed']:.4g} m/s")
    elif getattr(result, "pk", None) is not None and result.pk.attrs.get("message"):
        # no onset: what the p-k searched, per branch (a branch leaves the derivative table at its own speed)
        lines.extend(line.rstrip() for line in result.pk.attrs["message"].split("\n"))
    shown = nodes_shown(result, nodes) if rms else []
    extremes = extremes_at(result, shown, duration) if shown else None  # one peak() for every node shown
    for node in shown:
        rows = result.rms[result.rms["node"] == node]
        lines.append(f"RMS buffeting response at node {node} (x = {rows['x'].iloc[0]:g} m, "
                     f"s = {rows['s'].iloc[0]:g} m along the deck):")
        lines.append(f"  {'U (m/s)':>8}  {'p (m)':>10}  {'h (m)':>10}  {'alpha (rad)':>12}  {'alpha B/2 (m)':>13}")
        for row in rows.itertuples():
            lines.append(f"  {row.U:8.4g}  {row.p:10.4g}  {row.h:10.4g}  {row.alpha:12.4g}  "
                         f"{row.alpha * c.B / 2:13.4g}")
        lines.append(f"expected extremes at node {node} over {duration:g} s (mean +/- g RMS, Davenport's peak "
                     f"factor g):")
        lines.append(f"  {'U (m/s)':>8}  {'p min (m)':>10}  {'p max (m)':>10}  {'h min (m)':>10}  {'h max (m)':>10}  "
                     f"{'alpha min (rad)':>15}  {'alpha max (rad)':>15}")
        for row in extremes[extremes["node"] == node].itertuples():
            lines.append(f"  {row.U:8.4g}  {row.p_min:10.4g}  {row.p_max:10.4g}  {row.h_min:10.4g}  "
                         f"{row.h_max:10.4g}  {row.alpha_min:15.4g}  {row.alpha_max:15.4g}")
    lines.append(f"frequency axis: {result.frequencies.shape[1]} frequencies per speed; the largest change of an "
                 f"RMS when every other one is dropped: {100 * result.convergence:.2g} %")
    return lines


def _one_if_equal(values):
    values = np.atleast_1d(np.asarray(values, dtype=float))
    if np.allclose(values, values[0], rtol=1e-9, atol=0):  # a Rayleigh fit's anchors, equal to round-off
        return float(values[0])
    # a model's 30 Rayleigh ratios in full are a paragraph, not a line
    return values.tolist() if values.size <= DAMPING_SHOWN else \
        f"{values.min():.4g} to {values.max():.4g} over the {values.size} modes"


def _labels(labels) -> str:
    labels = list(labels)
    return ", ".join(labels) if len(labels) <= DAMPING_SHOWN else ", ".join(labels[:DAMPING_SHOWN]) + ", ..."


def write_buffeting_outputs(result, directory, nodes=None, duration=PEAK_DURATION) -> list[Path]:
    """``rms.csv``, ``mean.csv`` (headers with units, :data:`BUFFETING_UNITS`), ``peak.csv`` (the expected
    extremes over ``duration`` s at every node, :data:`PEAK_UNITS`), ``rms.png`` (RMS against U and along the
    deck) and ``spectra.png`` (the response PSD at the first chosen node) in ``directory``."""
    import matplotlib.pyplot as plt

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for name, table in (("rms", result.rms.rename(columns=BUFFETING_UNITS)),
                        ("mean", result.mean.rename(columns=BUFFETING_UNITS)),
                        ("peak", result.peak(duration).rename(columns=PEAK_UNITS))):
        path = directory / f"{name}.csv"
        table.to_csv(path, index=False, float_format="%.10g")
        written.append(path)
    node = nodes_shown(result, nodes)[0]
    for name, figure in (("rms", result.plot(node)), ("spectra", result.plot_spectra(node))):
        path = directory / f"{name}.png"
        figure.savefig(path, dpi=110)
        plt.close(figure)
        written.append(path)
    return written



# --- the report's buffeting section -------------------------------------------------------------------------

#: Speeds of the report's buffeting section when none are given: this many, evenly spaced up to 90 % of the
#: lower of the p-k flutter onset and the divergence speed.
N_REPORT_SPEEDS = 6


@dataclass
class BuffetingReport:
    """What the report's buffeting section shows: the ``result`` (:func:`flutterlab.buffeting`), the ``wind``,
    the ``summary`` (:class:`flutterlab.buffeting.DesignSummary`, None without ``U_ref``), the speeds asked
    for that were left out at or above the onset (``dropped``) and the onset or divergence ``limit``."""

    result: object
    wind: object
    summary: object
    dropped: list
    limit: float

    def lines(self, nodes=None, rms=True, duration=PEAK_DURATION) -> list[str]:
        lines = describe_buffeting(self.result, self.wind, nodes, rms=rms, duration=duration)
        if self.dropped:
            lines.append(f"speeds left out, at or above 97 % of the p-k onset / divergence speed "
                         f"{self.limit:.4g} m/s: {', '.join(f'{U:g}' for U in self.dropped)} m/s")
        if self.summary is None:
            lines.append("design summary: give a reference speed (--U-ref) for the flutter margin and the damping "
                         "thresholds")
        else:
            lines.append("design summary:")
            lines.extend("  " + line for line in self.summary.lines())
        return lines


def buffeting_report(inputs: Inputs, wind_file, coefficients_file=None, incidence=0.0, speeds=None, U_ref=None,
                     factor=1.0, thresholds=None, admittance=None, continuation="quasi-steady", rho=None,
                     damping=None, use=None, subdivisions=SUBDIVISIONS) -> BuffetingReport:
    """The buffeting section of ``flutterlab report``: the response at ``speeds`` (m/s; None: the default
    :data:`N_REPORT_SPEEDS` below the onset; those at or above 97 % of the onset or the divergence speed
    are left out and listed) and, with ``U_ref``, the design summary (:func:`flutterlab.buffeting.design_summary`;
    ``thresholds`` None: its own, :data:`flutterlab.buffeting.design.THRESHOLDS`)."""
    from ..buffeting import buffeting, design_summary, stable_speeds
    from ..buffeting.design import THRESHOLDS

    thresholds = THRESHOLDS if thresholds is None else thresholds
    B = (model_modes(inputs) if inputs.kind == "model" else inputs.modes).B_ref
    wind = read_wind_inputs(wind_file, coefficients_file, incidence, B=B)
    # the response needs the derivatives at every frequency: beyond the table's largest K they are held,
    # as `flutterlab buffeting` does by default (its smallest K continue by `continuation`)
    modes = buffeting_inputs(inputs, wind, continuation, held=True)
    use = parse_use(use, modes.labels) if isinstance(use, str) else use
    damping = modal_damping(inputs, modes, parse_damping(damping) if isinstance(damping, str) else damping, use)
    if speeds is None or (isinstance(speeds, str) and not speeds.strip()):
        top = multimode(modes, use=use, rho=rho, damping=damping)
        U_top = top.critical.U if top.critical is not None else top.U_searched[1]
        _, limit = stable_speeds(modes, [1.2 * U_top], wind.coefficients, rho=rho, damping=damping, use=use)
        upper = 0.9 * min(limit, 1.2 * U_top)
        asked = np.linspace(upper / N_REPORT_SPEEDS, upper, N_REPORT_SPEEDS)
    else:
        asked = parse_speeds(speeds.replace(",", " ").split() if isinstance(speeds, str) else speeds)
    chosen, limit = stable_speeds(modes, asked, wind.coefficients, rho=rho, damping=damping, use=use)
    if len(chosen) == 0:
        raise AnalysisInputError(f"buffeting: every speed asked for ({', '.join(f'{U:g}' for U in asked)} m/s) is at "
                                 f"or above 97 % of the flutter onset / divergence speed {limit:.4g} m/s")
    result = buffeting(modes, chosen, wind=wind.turbulence, coefficients=wind.coefficients,
                       admittance=admittance or wind.admittance, rho=rho, damping=damping, use=use,
                       subdivisions=subdivisions)
    summary = None
    if U_ref is not None:
        summary = design_summary(modes, U_ref, factor=factor, thresholds=thresholds, use=use, rho=rho,
                                 damping=damping)
    dropped = sorted(set(np.asarray(asked, float).tolist()) - set(np.asarray(chosen, float).tolist()))
    return BuffetingReport(result=result, wind=wind, summary=summary, dropped=dropped, limit=float(limit))
