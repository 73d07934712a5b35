"""Sphinx directives that put the direct solver's measured scaling on the book's performance page.

They read ``benchmarks/results/direct_scaling.csv`` and ``direct_scaling.json`` (written by
``benchmarks/bench_direct.py --scaling``) through ``benchmarks/scaling.py`` when the book is built, so the
page shows what was measured and nothing typed in; the page is rebuilt whenever the CSV changes.

- ``scaling-figure``: the plot (written to ``book/figures/generated/``, not committed);
- ``scaling-table`` with argument ``cost`` or ``parts``: the tables;
- ``scaling-facts``: machine, commits, exponent, ratio to the floor, peak memory, against issue 22's targets.
"""

from __future__ import annotations

import sys
from pathlib import Path

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective

ROOT = Path(__file__).resolve().parents[2]
FIGURE = Path("figures") / "generated" / "direct_scaling.png"


def _scaling():
    if str(ROOT / "benchmarks") not in sys.path:
        sys.path.insert(0, str(ROOT / "benchmarks"))
    import scaling

    return scaling


class _Measured(SphinxDirective):
    def _markdown(self, text: str):
        self.env.note_dependency(str(_scaling().CSV))
        self.env.note_dependency(str(_scaling().PROVENANCE))
        container = nodes.container()
        self.state.nested_parse(StringList(text.splitlines()), self.content_offset, container)
        return container.children


class ScalingFigure(_Measured):
    def run(self):
        scaling = _scaling()
        table = scaling.read()
        path = Path(self.env.srcdir) / FIGURE
        path.parent.mkdir(parents=True, exist_ok=True)
        fig = scaling.figure(table)
        fig.savefig(path, dpi=100)
        import matplotlib.pyplot as plt

        plt.close(fig)
        docdir = Path(self.env.doc2path(self.env.docname)).parent
        relative = Path(path).relative_to(docdir)
        return self._markdown(f"![The direct solver's cost per K against DOFs, measured]({relative.as_posix()})")


def _pipe_table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" ---: " for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


class ScalingTable(_Measured):
    required_arguments = 1

    def run(self):
        scaling = _scaling()
        table = scaling.read()
        which = self.arguments[0]
        if which not in ("cost", "parts"):
            raise self.error(f"scaling-table: 'cost' or 'parts', got {which!r}")
        header, rows = (scaling.cost_rows if which == "cost" else scaling.parts_rows)(table)
        return self._markdown(_pipe_table(header, rows))


class ScalingFacts(_Measured):
    def run(self):
        scaling = _scaling()
        table = scaling.read()
        s = scaling.summary(table, scaling.provenance())
        m = s["machine"]
        first, last = s["dates"]
        met = lambda ok: "met" if ok else "**not met**"  # noqa: E731
        text = "\n".join([
            f"- **Measured on** {m['cpu']}, {m['cores']} cores, {m['memory_GB']} GB; OPENBLAS_CORETYPE "
            f"{m['OPENBLAS_CORETYPE']}, OPENBLAS_NUM_THREADS {m['OPENBLAS_NUM_THREADS']}; Python {m['python']}, "
            f"numpy {m['numpy']}, scipy {m['scipy']}; commit {', '.join(f'`{c}`' for c in s['commits'])}, "
            f"{first[:16].replace('T', ' ')} to {last[:16].replace('T', ' ')} UTC. "
            f"Times are CPU seconds of the process (`time.process_time`). {s['note']}",
            f"- **Exponent**: the cost per K grows like DOFs^{s['exponent']:.2f} over the {s['sizes']} sizes "
            f"(least squares on log-log); target at most DOFs^{scaling.TARGET_EXPONENT}: "
            f"{met(s['exponent'] <= scaling.TARGET_EXPONENT)}. It is the product of two factors: the sparse "
            f"LUs per K, {s['LUs_range'][0]:.0f} to {s['LUs_range'][1]:.0f} (DOFs^{s['LU_exponent']:.2f}: the "
            f"longer bridges' roots take more expansions to converge), and the cost per LU with everything "
            f"else a K does (DOFs^{s['per_LU_exponent']:.2f}; the floor itself grows like "
            f"DOFs^{s['floor_exponent']:.2f}).",
            f"- **Against the floor** (one sparse LU of T(s) and one solve, measured in the same run): a K costs "
            f"{s['ratio_min']:.0f} to {s['ratio_max']:.0f} floors; target under {scaling.TARGET_FLOORS:.0f}: "
            f"{met(s['ratio_max'] < scaling.TARGET_FLOORS)}.",
            f"- **Peak memory** (the process's maximum resident set): {s['memory_MB']:,.0f} MB at "
            f"{s['memory_dofs']:,} DOFs (target under {scaling.TARGET_MEMORY_MB:,.0f} MB at about "
            f"{scaling.TARGET_MEMORY_DOFS:,}: {met(s['memory_MB'] < scaling.TARGET_MEMORY_MB)}), "
            f"{s['largest_MB']:,.0f} MB at {s['largest_dofs']:,} DOFs.",
            f"- **At {s['largest_dofs']:,} DOFs** a K takes {s['largest_LUs']:.0f} sparse LUs, and the LUs with "
            f"their solves are {100 * s['largest_lu_share']:.0f} % of its time.",
        ])
        return self._markdown(text)


def setup(app):
    app.add_directive("scaling-figure", ScalingFigure)
    app.add_directive("scaling-table", ScalingTable)
    app.add_directive("scaling-facts", ScalingFacts)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
