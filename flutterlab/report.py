"""Side-by-side comparison of reproduced numbers with the paper's printed ones.

Every reproduced table is kept in one tidy form, one row per number::

    table, item, quantity, paper, this_work, difference_percent, tolerance_percent, note

``difference_percent = 100 (this_work - paper) / paper``.  A difference larger than
:data:`EXPLAIN_ABOVE_PERCENT` must come with a note that explains it, and every row
states the tolerance it is held to; :func:`compare` refuses a table that breaks
either rule, so a notebook cannot print an unexplained discrepancy.  The tables
land as CSV under ``results/`` (one file per table), where the reproduction test
reads them back.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import FlutterlabError

#: Differences above this (in percent) need a written explanation.
EXPLAIN_ABOVE_PERCENT = 1.0

COLUMNS = ["table", "item", "quantity", "paper", "this_work",
           "difference_percent", "tolerance_percent", "note"]

REPOSITORY = Path(__file__).resolve().parents[1]
DATA = REPOSITORY / "data"
PAPER_TABLES = DATA / "paper"
RESULTS = REPOSITORY / "results"


def paper_table(name: str) -> pd.DataFrame:
    """A table of the paper as printed, from ``data/paper/<name>.csv``."""
    path = PAPER_TABLES / f"{name}.csv"
    if not path.is_file():
        known = sorted(p.stem for p in PAPER_TABLES.glob("*.csv"))
        raise FlutterlabError(f"no paper table {name!r} in {PAPER_TABLES} (known: {', '.join(known)})")
    return pd.read_csv(path, comment="#")


def compare(table: str, item, quantity, paper, this_work, tolerance_percent, note="") -> pd.DataFrame:
    """Tidy comparison rows; scalars broadcast against the sequences.

    Raises :class:`~flutterlab.errors.FlutterlabError` when a difference above
    :data:`EXPLAIN_ABOVE_PERCENT` has no note, or a difference exceeds its tolerance.
    """
    frame = pd.DataFrame({"item": item, "quantity": quantity, "paper": paper,
                          "this_work": this_work, "tolerance_percent": tolerance_percent,
                          "note": note}, index=None if np.ndim(item) else [0])
    frame.insert(0, "table", table)
    paper_values = frame["paper"].astype(float)
    ours = frame["this_work"].astype(float)
    frame["difference_percent"] = 100.0 * (ours - paper_values) / paper_values
    frame["note"] = frame["note"].fillna("").astype(str)
    frame = frame[COLUMNS]
    for row in frame.itertuples():
        where = f"{table}, {row.item}, {row.quantity}"
        if not np.isfinite(row.difference_percent):
            raise FlutterlabError(f"{where}: no number to compare (paper {row.paper}, this work {row.this_work})")
        if abs(row.difference_percent) > EXPLAIN_ABOVE_PERCENT and not row.note.strip():
            raise FlutterlabError(
                f"{where}: differs from the paper by {row.difference_percent:+.2f} % and no note explains why"
            )
        if abs(row.difference_percent) > row.tolerance_percent:
            raise FlutterlabError(
                f"{where}: differs from the paper by {row.difference_percent:+.2f} %, "
                f"beyond its stated tolerance of {row.tolerance_percent} %"
            )
    return frame.reset_index(drop=True)


def _formatted(frame: pd.DataFrame, digits: int) -> pd.DataFrame:
    shown = frame.drop(columns=["table"]).copy()
    for column in ("paper", "this_work"):
        shown[column] = shown[column].map(lambda v: f"{v:.{digits}f}")
    shown["difference_percent"] = shown["difference_percent"].map(lambda v: f"{v:+.2f}")
    # notes read from the left; pandas right-aligns text columns
    width = int(shown["note"].str.len().max()) if len(shown) else 0
    shown["note"] = shown["note"].str.ljust(width)
    return shown.rename(columns={"this_work": "this work", "difference_percent": "diff %",
                                 "tolerance_percent": "tol %"})


def display(frame: pd.DataFrame, digits: int = 3) -> str:
    """Fixed-format text of a comparison, for notebooks (deterministic for nbval)."""
    shown = _formatted(frame, digits)
    with pd.option_context("display.max_colwidth", 200, "display.width", 250):
        return shown.to_string(index=False, justify="left")


#: What a reproduced table is computed from: the package, the notebooks' sources and the data.
SOURCE_PATTERNS = ("flutterlab/**/*.py", "notebooks/*.md", "data/**/*")


def sources_digest(root=REPOSITORY) -> str:
    """sha256 over the files of SOURCE_PATTERNS under ``root`` (paths and contents, sorted): it
    changes whenever the code or the data that write a result do."""
    root = Path(root)
    digest = hashlib.sha256()
    files = sorted({path for pattern in SOURCE_PATTERNS for path in root.glob(pattern) if path.is_file()
                    and "__pycache__" not in path.parts})
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode("utf-8") + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def provenance_path(path) -> Path:
    """The provenance record written beside a result table: ``<name>.provenance.json``."""
    path = Path(path)
    return path.with_name(path.stem + ".provenance.json")


def save_result(frame: pd.DataFrame, name: str, directory=None) -> Path:
    """Write a result table to ``results/<name>.csv`` (or ``directory``), with its provenance
    beside it: the sha256 of the file as written and :func:`sources_digest` of the code and data
    that wrote it, so that an edited or a stale table is recognized (tests/test_reproduction.py)."""
    directory = Path(directory) if directory is not None else RESULTS
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"{name}.csv"
    frame.to_csv(path, index=False, float_format="%.10g")
    record = {"table": f"{name}.csv", "sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
              "sources": sources_digest()}
    provenance_path(path).write_text(json.dumps(record, indent=1) + "\n", encoding="utf-8")
    return path


# ----------------------------------------------------------------------------- which data a notebook runs on

@dataclass(frozen=True)
class Comparison:
    """Whether a notebook compares its results with the paper's (or a benchmark's), and why.

    True (``bool(comparison)``) only when the inputs are those the published numbers belong to,
    or when the caller asked for it; ``reason`` says which.
    """

    enabled: bool
    reason: str

    def __bool__(self) -> bool:
        return self.enabled


def _digest(path) -> str | None:
    """sha256 of what a reader takes from the file: a JSON file's parsed content (key order and
    layout aside), a CSV file's lines without ``#`` comments, blank lines and line-end spaces."""
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError):
        return None
    if Path(path).suffix.lower() == ".json":
        try:
            text = json.dumps(json.loads(text), sort_keys=True)
        except json.JSONDecodeError:
            return None
    else:
        text = "\n".join(line.strip() for line in text.splitlines()
                         if line.strip() and not line.lstrip().startswith("#"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def is_shipped(path, shipped: str) -> bool:
    """True when the file at ``path`` holds the data of the shipped ``data/<shipped>`` (sha256 of
    the data as read: comments and layout aside).

    Content, not name: a copy of the shipped data elsewhere counts (e.g. the provider's copy in
    ``shared/data/iabse``, which lacks our provenance comments), an edited file under the shipped
    name does not.
    """
    mine = _digest(path)
    return mine is not None and mine == _digest(DATA / shipped)


def decide_compare(compare=None, files=None, values=None) -> Comparison:
    """Whether a notebook compares with the published numbers: the ``compare`` parameter of every notebook.

    ``compare=None`` (the notebooks' default) means *automatic*: on only when every file of
    ``files`` (``{given path: shipped path under data/}``) has the content of the shipped data file
    and every value of ``values`` (``{name: (given, the published analysis')}``) equals the published
    one (to 1e-12 relative), off otherwise.  ``True`` or ``False`` overrides it (with ``True`` on
    other inputs the comparisons still refuse differences beyond their tolerances).
    """
    if compare is not None:
        state = "on" if compare else "off"
        return Comparison(bool(compare), f"comparisons with the published numbers and remarks on the shipped "
                                         f"data {state} (compare={compare!r})")
    different = [f"{Path(given).name} is not data/{shipped}" for given, shipped in (files or {}).items()
                 if not is_shipped(given, shipped)]
    for name, (given, published) in (values or {}).items():
        if not np.isclose(float(given), float(published), rtol=1e-12, atol=0.0):
            different.append(f"{name} = {given:g}, not {published:g}")
    if different:
        return Comparison(False, "comparisons with the published numbers and remarks on the shipped data off: "
                                 f"the inputs are not the shipped ones ({'; '.join(different)})")
    return Comparison(True, "comparisons with the published numbers and remarks on the shipped data on: "
                            "the inputs are the shipped ones")


def remark(comparison, text: str):
    """Show ``text`` (Markdown) only when ``comparison`` is on: prose about the shipped data.

    Notebooks keep their remarks on the default data in such cells (input hidden in the book), so
    that a run on other data does not claim things about numbers it did not compute.
    """
    if not comparison:
        return None
    from IPython.display import Markdown, display

    display(Markdown(text))
    return None


class Table:
    """A table for a notebook: HTML in the page (no index, wraps long text), fixed text for nbval.

    Both forms are deterministic (no random ids, as a pandas Styler would add), so nbval can
    compare the executed output.
    """

    def __init__(self, frame: pd.DataFrame):
        self.frame = frame

    def _repr_html_(self) -> str:
        return self.frame.to_html(index=False, na_rep="-", border=0, classes="flutterlab-table")

    def __repr__(self) -> str:
        with pd.option_context("display.max_colwidth", 200, "display.width", 250):
            return self.frame.to_string(index=False, na_rep="-")


def table(frame: pd.DataFrame, digits=None, first=()) -> Table:
    """A :class:`Table` of ``frame``: ``first`` columns moved to the front, floats rounded to ``digits``
    (an int, or ``{column: int}``); the index is dropped (make it a column to keep it)."""
    shown = frame[[c for c in first if c in frame.columns] + [c for c in frame.columns if c not in first]]
    if digits is not None:
        shown = shown.round(digits)
    return Table(shown.reset_index(drop=True))


def comparison_table(frame: pd.DataFrame, digits: int = 3) -> Table:
    """A comparison of :func:`compare` as a :class:`Table`: item, quantity, paper, this work, diff %, tol %, note."""
    return Table(_formatted(frame, digits))
