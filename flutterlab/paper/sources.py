"""Where the paper's data live, and whether an analysis runs on them.

The one place that knows the repository's data paths (:data:`DATA`, :data:`PAPER_TABLES`,
:data:`BENCHMARK`, :data:`RESULTS`) and the one test of "is this the shipped input":
:func:`is_shipped`, by the sha256 of the file's content as read (comments and layout aside).
:func:`decide_compare` turns it into the ``compare`` switch of every notebook.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPOSITORY = Path(__file__).resolve().parents[2]
DATA = REPOSITORY / "data"
PAPER_TABLES = DATA / "paper"
BENCHMARK = DATA / "benchmark"
RESULTS = REPOSITORY / "results"


def shipped(name: str) -> Path:
    """The path of a shipped input, ``data/<name>`` (e.g. ``"models/three_span_cable_stayed.json"``)."""
    return DATA / name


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
