r"""The flutter speed's uncertainty from the scatter of the measured derivatives; studies on Dask.

First order.  With independent standard deviations :math:`s_{ij}` of the measured values
:math:`v_{ij}` (derivative i at point j) and the exact point sensitivities of
:func:`flutterlab.sensitivity.sensitivity`,

.. math::  \mathrm{std}(U_f) \approx \Big(\sum_{ij} \big(\partial U_f/\partial v_{ij}\big)^2 s_{ij}^2\Big)^{1/2}.

Monte Carlo.  N tables with :math:`v_{ij} + s_{ij}\,\epsilon_{ij}` (standard normal), each
re-interpolated and analysed; sample k draws from the k-th child of
``numpy.random.SeedSequence(seed)``, so the samples are the same whichever worker runs them
and however many there are.

Distribution.  Every study is a list of independent analyses, mapped by :func:`map_analyses`
through ``dask.distributed``: an existing ``Client`` (e.g. ``Client("tcp://scheduler:8786")``
on a cluster) when one is passed or already active, else a ``LocalCluster`` started for the
call; ``client="serial"`` runs in this process without Dask (the reference the tests compare
with).  :func:`study` maps parameter variants (damping, air density, mode subsets, other
derivative tables or structures) the same way.
"""

from __future__ import annotations

import inspect
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import _validate
from .derivatives import FlutterDerivatives
from .derivatives import table as _derivative_table
from .cluster import dask_client
from .fem import Model
from .flutter.direct import direct
from .flutter.multimode import multimode
from .flutter.sensitivity import sensitivity
from .conventions import DERIVATIVE_NAMES
from .errors import AnalysisInputError, DerivativeDataError, FlutterlabError

__all__ = ["read_csv_with_std", "point_std", "first_order_std", "perturbed", "monte_carlo", "MonteCarlo",
           "map_analyses", "study", "FlutterAnalysis", "onset_summary"]

#: Suffix of a column of standard deviations in a derivative CSV (``H1_std`` next to ``H1``).
STD_SUFFIX = "_std"


# ----------------------------------------------------------------------------- scatter of the data

def read_csv_with_std(path, missing="error", extrapolate="raise"):
    """Measured derivatives and their standard deviations from one CSV.

    Columns as :meth:`FlutterDerivatives.from_csv`, plus ``<name>_std`` columns (e.g.
    ``H1_std``) giving the standard deviation of each measured value, in the same rows.
    Returns ``(derivatives, {name: std array in measured order})``.
    """
    source, (header_label, cells), rows = _derivative_table.read_csv_rows(path)
    names = [c.strip() for c in cells]
    std_columns = [i for i, n in enumerate(names) if n.endswith(STD_SUFFIX)]
    value_columns = [i for i in range(len(names)) if i not in std_columns]
    for row in rows:
        if len(row.cells) != len(names):
            raise DerivativeDataError(
                f"{source}, {row.label}: {len(row.cells)} cells, but the header has {len(names)} columns")

    def subset(columns, rename=lambda n: n):
        return ([rename(names[i]) for i in columns],
                [_derivative_table.Row(row.label, [row.cells[i] for i in columns]) for row in rows])

    header, value_rows = subset(value_columns)
    abscissa, series, absent = _derivative_table.parse_table(source, header_label, header, value_rows, missing)
    derivatives = FlutterDerivatives(series=series, absent=absent, extrapolate=extrapolate, name=source)
    std = {}
    if std_columns:
        x = names.index(abscissa)
        header, std_rows = subset([x] + std_columns, lambda n: n[: -len(STD_SUFFIX)] if n.endswith(STD_SUFFIX) else n)
        _, std_series, _ = _derivative_table.parse_table(source, header_label, header, std_rows, "zero")
        for name, s in std_series.items():
            where = f"{source}, column '{name}{STD_SUFFIX}'"
            if name not in series:
                raise DerivativeDataError(f"{where}: standard deviations of a derivative that is not measured")
            if s.ured.shape != series[name].ured.shape or not np.allclose(s.ured, series[name].ured, rtol=1e-12):
                raise DerivativeDataError(f"{where}: give a standard deviation in every row where {name} is measured,"
                                          " and only there")
            if np.any(s.values < 0):
                raise DerivativeDataError(f"{where}: a standard deviation is negative")
            std[name] = s.values
    return derivatives, std


def point_std(derivatives, std=None, cov=None) -> dict:
    """Standard deviations of every measured value: ``{name: array}`` in :meth:`measured` order.

    ``std``: such a dict (as :func:`read_csv_with_std` returns; derivatives not named have none);
    ``cov``: a coefficient of variation, one for all or ``{name: cov}``, giving ``cov * |v_ij|``.
    Both may be given (the std of a name in ``std`` wins).
    """
    if derivatives.is_analytic:
        raise AnalysisInputError("point_std: an analytic set has no measured points to scatter")
    if std is not None:
        std = checked_std(std, derivatives, "point_std")
    if isinstance(cov, dict):
        _known_names(cov, "point_std: cov")
        cov = {name: _coefficient_of_variation(c, f"point_std: cov[{name!r}]") for name, c in cov.items()}
    elif cov is not None:
        cov = _coefficient_of_variation(cov, "point_std: cov")
    out = {}
    for name in DERIVATIVE_NAMES:
        _, values = derivatives.measured(name)
        if not values.size:
            continue
        c = cov.get(name) if isinstance(cov, dict) else cov
        if std is not None and name in std:
            out[name] = std[name]
        elif c is not None:
            out[name] = c * np.abs(values)
    if isinstance(cov, dict):
        unmeasured = sorted(set(cov) - set(out))
        if unmeasured:
            raise AnalysisInputError(f"point_std: coefficients of variation for {unmeasured}, which have no measured "
                                     "points")
    return out


#: A coefficient of variation above this is almost surely a percentage (5 meaning 5 %).
MAX_COV = 1.0


def _coefficient_of_variation(value, where) -> float:
    ratio, marked = _validate.percentage(value, where)
    if not (np.isfinite(ratio) and ratio >= 0):
        raise AnalysisInputError(f"{where} = {_validate.show(value)}: a coefficient of variation is >= 0")
    if ratio > MAX_COV and not marked:
        raise AnalysisInputError(f"{where} = {ratio:g} is not a plausible coefficient of variation (above "
                                 f"{MAX_COV:g}): for {ratio:g} %, give {ratio / 100:g}; to use {ratio:g} as such, "
                                 f"write '{ratio * 100:g}%'")
    return ratio


def _known_names(named, where) -> None:
    if not isinstance(named, dict):
        raise AnalysisInputError(f"{where} must be a dict {{derivative name: ...}} (point_std(derivatives, cov=0.05) "
                                 f"makes one of standard deviations), got {type(named).__name__}")
    for name in named:
        if name not in DERIVATIVE_NAMES:
            raise AnalysisInputError(f"{where}: unknown derivative {name!r}{_validate.nearest(name, DERIVATIVE_NAMES)}; "
                                     f"the names are {', '.join(DERIVATIVE_NAMES)}")


def checked_std(std, derivatives=None, where="std") -> dict:
    """``{name: array}`` of standard deviations, checked: derivative names, finite values >= 0, and (with
    ``derivatives``) one per measured point of that derivative."""
    _known_names(std, where)
    out = {}
    for name, values in std.items():
        s = _validate.numbers_array(values, f"{name}", where, AnalysisInputError)
        if s.ndim != 1 or (s < 0).any():
            raise AnalysisInputError(f"{where}: {name} must be one standard deviation >= 0 per measured point, "
                                     f"got {_validate.show(values)}")
        if derivatives is not None:
            n = derivatives.measured(name)[1].size
            if not n:
                raise AnalysisInputError(f"{where}: standard deviations for {name}, which has no measured points")
            if s.size != n:
                raise AnalysisInputError(f"{where}: {name} has {n} measured points, {s.size} standard deviations given")
        out[name] = s
    return out


def first_order_std(table, std) -> float:
    """``std(U_f)`` to first order from a :func:`~flutterlab.sensitivity.sensitivity` table's points."""
    std = checked_std(std, where="first_order_std")
    if not isinstance(table, pd.DataFrame) or not {"kind", "deck", "name", "dU_dp"} <= set(table.columns):
        raise AnalysisInputError("first_order_std: give the table of flutterlab.sensitivity.sensitivity(result)")
    points = table[table["kind"] == "point"]
    if not len(points):
        raise AnalysisInputError("first_order_std: the sensitivity table has no point rows: compute it with "
                                 "kinds=('point',) (the default)")
    total, used = 0.0, set()
    for (deck, name), rows in points.groupby(["deck", "name"], sort=False):
        if name in std:
            if len(rows) != std[name].size:
                raise AnalysisInputError(f"first_order_std: {name} has {len(rows)} points in the table, "
                                         f"{std[name].size} standard deviations given")
            total += float(np.sum((rows["dU_dp"].to_numpy() * std[name]) ** 2))
            used.add(name)
    missing = sorted(set(std) - used)
    if missing:
        raise AnalysisInputError(f"first_order_std: standard deviations for {missing}, which have no points in the "
                                 "sensitivity table")
    return float(np.sqrt(total))


def std_contributions(table, std) -> pd.Series:
    """First-order std of U_f (m/s) from each derivative's scatter alone (:func:`first_order_std` of
    ``{name: std[name]}``), largest first; their root sum of squares is the total's."""
    return pd.Series({name: first_order_std(table, {name: s}) for name, s in std.items()},
                     dtype=float).sort_values(ascending=False)


def perturbed(derivatives, std, rng):
    """One Monte Carlo table: every measured value plus ``std * N(0, 1)``, re-interpolated.

    The normal draws are taken in DERIVATIVE_NAMES order, point by point, from ``rng``.
    """
    if not isinstance(rng, np.random.Generator):
        raise AnalysisInputError(f"perturbed: rng must be a numpy.random.Generator (numpy.random.default_rng(seed)), "
                                 f"got {type(rng).__name__}")
    std = checked_std(std, derivatives, "perturbed")
    values = {}
    for name in DERIVATIVE_NAMES:
        if name in std:
            base = derivatives.measured(name)[1]
            values[name] = base + np.asarray(std[name]) * rng.standard_normal(base.size)
    return derivatives.with_values(values)


# ----------------------------------------------------------------------------- analyses

@dataclass(frozen=True)
class FlutterAnalysis:
    """``FlutterAnalysis(structure, **options)(derivatives=None, **changes)``: the analysis to repeat.

    ``structure`` is a :class:`~flutterlab.modes.Modes` (analysed by :func:`multimode`) or a
    :class:`~flutterlab.fem.Model` (by :func:`direct`); ``options`` the solver's keyword
    arguments.  Calling it with other ``derivatives`` (and option changes) re-runs it; it is a
    plain, picklable object, so it ships to Dask workers.
    """

    structure: object
    options: dict = field(default_factory=dict)

    def __init__(self, structure, **options):
        _solver_options(structure, options)
        object.__setattr__(self, "structure", structure)
        object.__setattr__(self, "options", dict(options))

    def __call__(self, derivatives=None, **changes):
        _solver_options(self.structure, changes)
        structure = self.structure
        if derivatives is not None:
            structure = structure.with_derivatives(derivatives)
        if isinstance(structure, Model):  # one sample's sweep draws no bar under the study's own
            return direct(structure, **{"progress": False, **self.options, **changes})
        return multimode(structure, **{**self.options, **changes})


def _solver_options(structure, options) -> None:
    """Refuse an option the structure's solver (:func:`direct` for a Model, else :func:`multimode`) lacks."""
    solver = direct if isinstance(structure, Model) else multimode
    known = [name for name in inspect.signature(solver).parameters if name not in ("model", "modes")]
    for name in options:
        if name not in known:
            raise AnalysisInputError(f"FlutterAnalysis: {solver.__name__} has no option {name!r}"
                                     f"{_validate.nearest(name, known)}; its options are {', '.join(known)}")


def onset_summary(result) -> dict:
    """What a study keeps of one analysis: U, omega, K and mode of the critical state (NaN when none)."""
    c = result.critical
    if c is None:
        return {"U": np.nan, "omega": np.nan, "K": np.nan, "mode": "", "flutter": False, "failed": False,
                "message": result.message}
    return {"U": c.U, "omega": c.omega, "K": c.K, "mode": c.mode, "flutter": True, "failed": False, "message": ""}


def _progress(iterable, total, progress, what):
    if not progress:
        return iterable
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, desc=what, leave=False)


def _run_batch(batch, function, **shared):
    return [function(item, **shared) for item in batch]


#: Tasks per worker thread when items are batched: enough to balance the load, few enough that
#: Dask's per-task overhead (about a millisecond) stays small against analyses of ~20 ms.
BATCHES_PER_THREAD = 8


def map_analyses(function, items, client=None, progress=True, n_workers=None, shared=None, what="analyses",
                 batch_size=None):
    """``[function(item, **shared) for item in items]``, through dask.distributed.

    ``client``: a ``distributed.Client`` (any cluster) or its address, ``None`` (the active
    client, else a ``LocalCluster`` of ``n_workers`` single-threaded worker processes for this
    call), ``"local"`` (such a LocalCluster) or ``"serial"`` (this process, no Dask): as
    everywhere, :func:`flutterlab.cluster.dask_client`.  ``shared`` keyword arguments (a structure, a base
    table) are sent to the workers once, not with every item.  Items travel in batches of
    ``batch_size`` (default: about BATCHES_PER_THREAD tasks per worker thread).  Results keep the
    order of ``items`` whatever order they finish in.
    """
    items = list(items)
    shared = dict(shared or {})
    with dask_client(client, n_workers, default="active", where="map_analyses") as active:
        if active is None:
            return [function(item, **shared) for item in _progress(items, len(items), progress, what)]
        from distributed import as_completed

        if batch_size is None:
            threads = max(sum(active.nthreads().values()), 1)
            batch_size = max(1, -(-len(items) // (BATCHES_PER_THREAD * threads)))
        batches = [items[i:i + batch_size] for i in range(0, len(items), batch_size)]
        scattered = {k: active.scatter(v, broadcast=True) for k, v in shared.items()}
        futures = active.map(_run_batch, batches, function=function, pure=False, **scattered)
        for _ in _progress(as_completed(futures), len(futures), progress, what):
            pass
        return [output for batch in active.gather(futures) for output in batch]


def _study_item(variant, analysis):
    changes = dict(variant)
    derivatives = changes.pop("derivatives", None)
    try:
        return onset_summary(analysis(derivatives, **changes))
    except FlutterlabError as error:
        return {"U": np.nan, "omega": np.nan, "K": np.nan, "mode": "", "flutter": False, "failed": True,
                "message": str(error)}


def study(analysis, variants, client=None, progress=True, n_workers=None) -> pd.DataFrame:
    """A parameter study: one analysis per variant (a dict of solver options, optionally with
    ``derivatives``), e.g. ``[{"damping": x} for x in (0.002, 0.005)]`` or ``[{"use": [...]}, ...]``.

    ``analysis`` is a :class:`FlutterAnalysis`.  Returns one row per variant: its entries and
    the :func:`onset_summary`.
    """
    variants = [dict(v) for v in variants]
    rows = map_analyses(_study_item, variants, client=client, progress=progress, n_workers=n_workers,
                        shared={"analysis": analysis}, what="study")
    labels = pd.DataFrame([{k: (v if np.ndim(v) == 0 and not hasattr(v, "evaluate") else repr(v))
                            for k, v in variant.items()} for variant in variants])
    return pd.concat([labels, pd.DataFrame(rows)], axis=1)


# ----------------------------------------------------------------------------- Monte Carlo

def _mc_sample(task, analysis, derivatives, std):
    index, seed = task
    rng = np.random.default_rng(seed)
    summary = _study_item({"derivatives": perturbed(derivatives, std, rng)}, analysis)
    return {"sample": index, **summary}


@dataclass
class MonteCarlo:
    """Samples of the critical state and their statistics against the first-order estimate."""

    samples: pd.DataFrame
    U_nominal: float
    first_order_std: float
    seed: int

    @property
    def summary(self) -> pd.Series:
        """The statistics of U_f over the samples, with what the samples that did not flutter allow.

        A sample that finds no flutter in the range searched has its U_f above that range: the
        sample is censored, not absent.  So ``q05`` (the 5 % quantile) counts such samples as
        larger than every onset found (defined while fewer than 95 % of them are censored), and
        ``mean`` and ``std`` are NaN as soon as one sample is censored (they are not known then);
        ``mean_fluttering`` and ``std_fluttering`` are over the fluttering samples only, a lower
        bound and its scatter.  ``no_flutter`` is the fraction censored, ``failed`` the fraction
        whose analysis raised an error (left out of every statistic, with their messages in
        ``samples``).
        """
        samples = self.samples
        failed = samples["failed"].to_numpy(dtype=bool) if "failed" in samples else np.zeros(len(samples), bool)
        fluttering = samples["flutter"].to_numpy(dtype=bool)
        U = samples.loc[fluttering, "U"].to_numpy(dtype=float)
        solved = int(np.count_nonzero(~failed))
        censored = solved - U.size
        # censored samples as +inf: a quantile that does not reach them is exact
        ranked = np.sort(np.concatenate([U, np.full(censored, np.inf)]))
        q05 = np.nan
        if ranked.size:
            with np.errstate(invalid="ignore"):
                q05 = float(np.quantile(ranked, 0.05))
            q05 = q05 if np.isfinite(q05) else np.nan
        complete = censored == 0
        return pd.Series({
            "n": len(samples), "U_nominal": self.U_nominal,
            "mean": U.mean() if complete and U.size else np.nan,
            "std": U.std(ddof=1) if complete and U.size > 1 else np.nan,
            "q05": q05,
            "mean_fluttering": U.mean() if U.size else np.nan,
            "std_fluttering": U.std(ddof=1) if U.size > 1 else np.nan,
            "no_flutter": censored / max(solved, 1),
            "failed": float(np.count_nonzero(failed)) / max(len(samples), 1),
            "first_order_std": self.first_order_std,
            "first_order_q05": self.U_nominal - 1.6448536269514722 * self.first_order_std,
        })

    def plot(self, ax=None, bins=30):
        """Histogram of U_f with the first-order normal density N(U_nominal, std_1) over it."""
        if ax is None:
            from matplotlib.figure import Figure

            fig = Figure(figsize=(8.0, 4.0), layout="constrained")
            ax = fig.subplots()
        else:
            fig = ax.figure
        U = self.samples.loc[self.samples["flutter"], "U"].to_numpy()
        shown = f"{U.size} samples" if U.size == len(self.samples) else \
            f"the {U.size} of {len(self.samples)} samples that flutter in the range searched"
        ax.hist(U, bins=bins, density=True, color="#6f9bc8", edgecolor="white", linewidth=0.5,
                label=f"Monte Carlo ({shown})")
        s = self.first_order_std
        grid = np.linspace(min(U.min(), self.U_nominal - 4 * s), max(U.max(), self.U_nominal + 4 * s), 300)
        if s > 0:
            ax.plot(grid, np.exp(-0.5 * ((grid - self.U_nominal) / s) ** 2) / (s * np.sqrt(2 * np.pi)), "k-",
                    label=f"first order: {self.U_nominal:.4g} ± {s:.3g} m/s")
            ax.axvspan(self.U_nominal - s, self.U_nominal + s, color="0.93", zorder=0, label="first order ± 1 std")
        ax.axvline(self.U_nominal, color="k", lw=0.8, ls=":")
        ax.set_xlabel("flutter speed  U_f (m/s)")
        ax.set_ylabel("density")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
        return fig


def monte_carlo(analysis, derivatives, std, n, seed=0, client=None, progress=True, n_workers=None) -> MonteCarlo:
    """``n`` analyses with perturbed derivative tables (Gaussian at the measured points).

    ``analysis`` a :class:`FlutterAnalysis`, ``derivatives`` the nominal table, ``std`` as
    :func:`point_std` returns.  Sample k uses the k-th child of ``SeedSequence(seed)``: the
    samples do not depend on the client or the number of workers.  ``client`` as for
    :func:`map_analyses`.  The nominal analysis and its first-order std are computed here.
    """
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise AnalysisInputError(f"monte_carlo: n must be a positive integer, got {n!r}")
    if not isinstance(analysis, FlutterAnalysis):
        raise AnalysisInputError(f"monte_carlo: analysis must be a FlutterAnalysis(structure, **options), got "
                                 f"{type(analysis).__name__}")
    if not isinstance(derivatives, FlutterDerivatives) or derivatives.is_analytic:
        raise AnalysisInputError("monte_carlo: derivatives must be a measured FlutterDerivatives table")
    std = checked_std(std, derivatives, "monte_carlo: std")
    if not (_validate.is_integer(seed) and seed >= 0) and not isinstance(seed, np.random.SeedSequence):
        raise AnalysisInputError(f"monte_carlo: seed must be an integer >= 0 or a numpy SeedSequence, got "
                                 f"{_validate.show(seed)}")
    nominal = analysis(derivatives)
    if nominal.critical is None:
        raise AnalysisInputError(f"monte_carlo: the nominal analysis finds no flutter ({nominal.message})")
    table = sensitivity(nominal, kinds=("point",))
    children = np.random.SeedSequence(seed).spawn(int(n))
    rows = map_analyses(_mc_sample, list(enumerate(children)), client=client, progress=progress,
                        n_workers=n_workers, shared={"analysis": analysis, "derivatives": derivatives, "std": std},
                        what="Monte Carlo")
    return MonteCarlo(pd.DataFrame(rows), nominal.critical.U, first_order_std(table, std), seed)
