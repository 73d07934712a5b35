"""The ``flutterlab`` command: a flutter run, an HTML report, or a check of an input file.

::

    flutterlab flutter --modes MODES.json --derivatives FD.csv [--use V-S-1,T-S-1] [--rho 1.22] [--damping 0.003] [--out DIR]
    flutterlab flutter --model MODEL.json [--derivatives FD.csv] [--rho] [--damping] [--out DIR]
    flutterlab buffeting --modes MODES.json --derivatives FD.csv --wind WIND.json [--coefficients C.csv] -U 15 30 45
                       [--nodes 26,36] [--U-ref 45 --factor 1.2 --thresholds 0,0.005] [--out DIR]
    flutterlab report  --modes MODES.json --derivatives FD.csv -o report.html
    flutterlab check   FD.csv | MODES.json | SECTION.json | MODEL.json ...

Relative paths are read from the current directory.  Bad input ends with the
flutterlab error message on stderr and exit status 1 (2 for a usage error), no traceback.
Each subcommand loads only the modules it runs, so that a one-shot command starts fast.
"""

from __future__ import annotations

import argparse
import os
import sys
import warnings

import flutterlab  # flutterlab.buffeting: loaded on first use (the package's lazy names)
from ..errors import FlutterlabError, FlutterlabWarning, show_warnings_plainly
from .. import __version__, app
from ..defaults import AIR_DENSITY, CONTINUATIONS, MODEL_BUFFETING_MODES, PEAK_DURATION, SUBDIVISIONS

# Each subcommand reaches what it runs through ``app.check``, ``app.workflow``, ``app.html_report``
# (loaded on first use, flutterlab/app/__init__.py) and ``flutterlab.buffeting``: ``flutterlab check``
# imports neither the solvers nor pandas and scipy (tests/test_cli.py), and nothing here loads numpy
# before ``main`` has chosen its BLAS threads (BLAS_THREADS).

#: BLAS threads of a run from the command line, unless the user's environment sets them: the solvers
#: do many small dense products and eigenproblems, for which more threads only add synchronisation
#: (issue 23: the 244-DOF three-span bridge took 14 s on one thread and 136 s on two, on the same
#: loaded 2-core machine; the Makefile's tests run on one for the same reason).
BLAS_THREADS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

EXIT_BAD_INPUT = 1


def _structure_arguments(parser):
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--modes", metavar="FILE.json", help="modes sampled at deck nodes (data/modes/README.md)")
    group.add_argument("--section", metavar="FILE.json", help="a section model (data/modes/section_model.json)")
    group.add_argument("--model", metavar="FILE.json",
                       help="a flutterlab finite-element model (data/README.md): direct analysis")
    parser.add_argument("--derivatives", metavar="FILE.csv",
                        help="flutter-derivative table (needed with --modes and --section; "
                             "with --model it replaces the derivatives every deck names)")
    parser.add_argument("--use", metavar="LABELS",
                        help="modes to combine: comma-separated labels, or their numbers from 1 as "
                             "`flutterlab check` prints them (default: all)")
    parser.add_argument("--rho", type=float, metavar="KG_M3",
                        help=f"air density (default: the file's 'rho', else {AIR_DENSITY:g})")
    parser.add_argument("--damping", metavar="RATIO",
                        help="modal damping ratio, or one per mode comma-separated (default: the file's "
                             "'damping_ratio', else 0; for a model: Rayleigh through modes 1 and 2)")
    _derivative_arguments(parser)
    parser.add_argument("--strict", action="store_true",
                        help="treat the plausibility warnings (deck width, mass and inertia ratios, lowest "
                             "frequency, air density) as errors")
    parser.add_argument("--K", metavar="KMIN,KMAX[,N]",
                        help="reduced frequencies K = B omega / U searched: a geometric grid of N points "
                             "(default 41) from KMIN to KMAX (default: the derivative table's range)")


def _cluster_arguments(parser):
    parser.add_argument("--cluster", metavar="WHERE",
                        help="solve a model's K sweep on Dask: 'local' (worker processes on this machine) or a "
                             "scheduler's address (tcp://host:8786); the results are the serial ones")
    parser.add_argument("--workers", type=int, metavar="N",
                        help="worker processes of --cluster local (default: one per core)")


def _derivative_arguments(parser, extrapolate="raise"):
    parser.add_argument("--missing", choices=("error", "zero"), default="error",
                        help="derivative columns absent from the table: refuse the table (error, the default) "
                             "or take them as zero (zero: e.g. a table of the 8 usual H1-H4, A1-A4)")
    parser.add_argument("--extrapolate", choices=("raise", "hold", "linear"), default=extrapolate,
                        help=f"beyond the table's measured K: refuse (raise), hold the end values "
                             f"(hold) or continue the end slopes (linear); default {extrapolate}")


def _buffeting_arguments(parser):
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--modes", metavar="FILE.json", help="modes sampled at deck nodes (data/modes/README.md)")
    group.add_argument("--section", metavar="FILE.json", help="a section model (data/modes/section_model.json)")
    group.add_argument("--model", metavar="FILE.json",
                       help=f"a flutterlab finite-element model (data/README.md): its {MODEL_BUFFETING_MODES} lowest "
                            "natural modes")
    parser.add_argument("--derivatives", metavar="FILE.csv",
                        help="flutter-derivative table (needed with --modes and --section; with --model it replaces "
                             "the derivatives every deck names)")
    parser.add_argument("--wind", metavar="WIND.json", required=True,
                        help="turbulence, static coefficients (or a coefficient table) and admittance "
                             "(data/README.md, 'Wind JSON')")
    parser.add_argument("--coefficients", metavar="FILE.csv",
                        help="a table of CD, CL, CM against incidence (data/README.md); replaces the wind file's")
    parser.add_argument("--incidence", type=float, default=0.0, metavar="DEG",
                        help="mean incidence of --coefficients, degrees (default 0)")
    parser.add_argument("-U", "--speeds", nargs="+", required=True, metavar="U",
                        help="mean wind speeds (m/s), below the flutter onset")
    parser.add_argument("--nodes", nargs="+", metavar="NODE",
                        help="deck nodes whose RMS to print, by their id in the modes file (default: midspan)")
    parser.add_argument("--admittance", choices=("unity", "davenport", "sears"),
                        help="aerodynamic admittance on the force amplitude (default: the wind file's, else unity)")
    parser.add_argument("--continuation", choices=CONTINUATIONS, default="quasi-steady",
                        help="beyond the table's largest reduced velocity: the quasi-steady derivatives of the "
                             "static coefficients (default) or the --extrapolate rule (none)")
    parser.add_argument("--subdivisions", type=int, default=SUBDIVISIONS, metavar="N",
                        help=f"sub-intervals between deck nodes on which the load's coherence is integrated "
                             f"(default {SUBDIVISIONS}; 1: at the nodes only)")
    parser.add_argument("--use", metavar="LABELS", help="modes to combine: labels, or their numbers from 1 "
                                                        "(default: all)")
    parser.add_argument("--rho", type=float, metavar="KG_M3",
                        help=f"air density (default: the file's 'rho', else {AIR_DENSITY:g})")
    parser.add_argument("--damping", metavar="RATIO",
                        help="modal damping ratio, or one per mode comma-separated (default: the file's, else 0; "
                             "for a model: Rayleigh through modes 1 and 2, as its flutter analysis)")
    parser.add_argument("--U-ref", dest="U_ref", type=float, metavar="M_S",
                        help="reference wind speed of the design summary: flutter margin U_f / U_ref and the "
                             "speeds where each branch's damping crosses --thresholds")
    parser.add_argument("--factor", type=float, default=1.0, help="required U_f / U_ref (default 1)")
    parser.add_argument("--thresholds", default="0,0.005", metavar="RATIOS",
                        help="damping ratios of the design summary, comma-separated (default 0,0.005: 0 and 0.5 %%)")
    parser.add_argument("--duration", default=PEAK_DURATION, metavar="S",
                        help=f"duration of the expected extremes, mean +/- g RMS with Davenport's peak factor g "
                             f"(s; default {PEAK_DURATION:g})")
    parser.add_argument("--out", metavar="DIR", help="write rms.csv, mean.csv, peak.csv, rms.png and spectra.png here")
    _derivative_arguments(parser, extrapolate="hold")
    parser.add_argument("--strict", action="store_true", help="treat the plausibility warnings as errors")


EXAMPLES = """examples:
  flutterlab flutter --modes data/modes/full_bridge_modes.json --derivatives data/derivatives/bb3_derivatives.csv
  flutterlab flutter --section data/modes/section_model.json --derivatives data/derivatives/storebaelt_derivatives.csv --K 0.2,2,60
  flutterlab flutter --modes my_modes.json --derivatives eight_derivatives.csv --missing zero --use V-S-1,T-S-1 --out run/
  flutterlab flutter --model data/models/cantilever_airfoil.json --damping 0.005
  flutterlab check data/derivatives/bb3_derivatives.csv data/modes/full_bridge_modes.json
  flutterlab report --modes data/modes/full_bridge_modes.json --derivatives data/derivatives/bb3_derivatives.csv -o report.html
  flutterlab buffeting --modes data/modes/full_bridge_modes.json --derivatives data/derivatives/bb3_derivatives.csv --wind data/wind/iabse_tg31_2a_wind.json -U 15 30 45 60 --U-ref 45 --factor 1.2
"""


def build_parser() -> argparse.ArgumentParser:

    parser = argparse.ArgumentParser(prog="flutterlab", description=__doc__.split("\n\n")[0], epilog=EXAMPLES,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"flutterlab {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, help, example):
        return commands.add_parser(name, help=help, description=help, epilog=f"example:\n  {example}",
                                   formatter_class=argparse.RawDescriptionHelpFormatter)

    flutter = command("flutter", "flutter analysis: print the critical state and the onsets",
                      "flutterlab flutter --modes data/modes/full_bridge_modes.json "
                      "--derivatives data/derivatives/bb3_derivatives.csv --out run/")
    _structure_arguments(flutter)
    flutter.add_argument("--out", metavar="DIR",
                         help="write branches.csv, onsets.csv, participation.csv and v-g.png here")
    flutter.add_argument("--quiet", action="store_true",
                         help="no progress bar (a model's K sweep shows one on a terminal after a few seconds)")
    _cluster_arguments(flutter)
    flutter.set_defaults(run=run_flutter)

    buffeting = command("buffeting", "buffeting response below flutter: print the RMS at deck nodes",
                        "flutterlab buffeting --modes data/modes/full_bridge_modes.json --derivatives "
                        "data/derivatives/bb3_derivatives.csv --wind data/wind/iabse_tg31_2a_wind.json -U 15 30 45 60")
    _buffeting_arguments(buffeting)
    buffeting.set_defaults(run=run_buffeting)

    report = command("report", "a self-contained HTML flutter report (executes a notebook)",
                     "flutterlab report --modes data/modes/full_bridge_modes.json "
                     "--derivatives data/derivatives/bb3_derivatives.csv -o report.html")
    _structure_arguments(report)
    _cluster_arguments(report)
    report.add_argument("-o", "--output", required=True, metavar="REPORT.html", help="the HTML page to write")
    report.add_argument("--title", default="", help="title of the report (default: from the inputs)")
    report.add_argument("--notebook", metavar="FILE.ipynb", help="also keep the executed notebook here")
    report.add_argument("--out", metavar="DIR", help="also keep branches.csv, onsets.csv, participation.csv here")
    report.add_argument("--show-code", action="store_true", help="keep the code cells in the page")
    report.add_argument("--quiet", action="store_true", help="no progress bar")
    section = report.add_argument_group("buffeting section (with --wind; options as for flutterlab buffeting)")
    section.add_argument("--wind", metavar="WIND.json", help="turbulence, static coefficients and admittance: adds "
                                                              "the buffeting section and the design summary")
    section.add_argument("--coefficients", metavar="FILE.csv", help="a table of CD, CL, CM against incidence")
    section.add_argument("--incidence", type=float, default=0.0, metavar="DEG", help="mean incidence of --coefficients")
    section.add_argument("-U", "--speeds", nargs="+", metavar="U",
                         help="mean wind speeds (m/s; default: six up to 90 %% of the flutter onset)")
    section.add_argument("--nodes", nargs="+", metavar="NODE", help="deck nodes tabulated (default: midspan)")
    section.add_argument("--admittance", choices=("unity", "davenport", "sears"),
                         help="aerodynamic admittance (default: the wind file's, else unity)")
    section.add_argument("--continuation", choices=CONTINUATIONS, default="quasi-steady",
                         help="beyond the table's largest reduced velocity (default: quasi-steady)")
    section.add_argument("--subdivisions", type=int, default=SUBDIVISIONS, metavar="N",
                         help=f"sub-intervals between deck nodes for the load's coherence (default {SUBDIVISIONS})")
    section.add_argument("--duration", default=PEAK_DURATION, metavar="S",
                         help=f"duration of the expected extremes (s; default {PEAK_DURATION:g})")
    section.add_argument("--U-ref", dest="U_ref", type=float, metavar="M_S",
                         help="reference wind speed of the design summary (flutter margin U_f / U_ref)")
    section.add_argument("--factor", type=float, default=1.0, help="required U_f / U_ref (default 1)")
    section.add_argument("--thresholds", default="0,0.005", metavar="RATIOS",
                         help="damping ratios of the design summary (default 0,0.005)")
    report.set_defaults(run=run_report)

    check = command("check", "read input files and say what they hold, or what is wrong",
                    "flutterlab check data/derivatives/bb3_derivatives.csv data/modes/full_bridge_modes.json")
    check.add_argument("files", nargs="+", metavar="FILE", help="derivative or static-coefficient table (.csv), modes, section, model or wind file (.json)")
    _derivative_arguments(check)
    check.set_defaults(run=run_check)
    return parser


def _inputs(args):

    return app.workflow.read_inputs(modes_file=args.modes, section_file=args.section, model_file=args.model,
                       derivatives_file=args.derivatives, missing=args.missing, extrapolate=args.extrapolate)


def run_flutter(args) -> int:

    workflow = app.workflow
    _check_use(args)
    _check_out(args)
    inputs = _inputs(args)
    result = workflow.analyse(inputs, use=args.use, rho=args.rho, damping=args.damping, K=args.K,
                              progress=not args.quiet, cluster=args.cluster, workers=args.workers)
    print("\n".join(workflow.describe_inputs(inputs, result)))
    print("\n".join(workflow.describe_result(result, inputs=inputs)))
    if args.out:
        for path in workflow.write_outputs(result, args.out):
            print(f"wrote {path}")
    return 0


def _check_subdivisions(args):
    if args.subdivisions < 1:
        raise FlutterlabError(f"--subdivisions {args.subdivisions}: give a whole number >= 1 (sub-intervals of each "
                              "interval between deck nodes; 1 integrates the coherence at the nodes only)")


def _check_out(args):
    """``--out DIR`` checked before the analysis: an existing file there would be found only after it."""
    out = getattr(args, "out", None)
    if out and os.path.exists(out) and not os.path.isdir(out):
        raise FlutterlabError(f"--out {out}: a file of that name exists; give a directory for the results")


def _check_use(args):
    if args.use is not None and not args.use.strip(", "):
        raise FlutterlabError(f"--use {args.use!r} names no mode: give labels or numbers from 1 (as `flutterlab "
                              "check` prints them), or leave --use out to combine all")


def _design_thresholds(args) -> list:
    """``--thresholds`` as damping ratios, with ``--U-ref`` and ``--factor`` checked before any analysis."""
    try:
        thresholds = [float(t) for t in args.thresholds.split(",") if t.strip()]
    except ValueError:
        raise ValueError(f"--thresholds {args.thresholds!r}: give damping ratios, comma-separated") from None
    if args.U_ref is not None:
        flutterlab.buffeting.design_settings(args.U_ref, args.factor, thresholds,
                                             names=("--U-ref", "--factor", "--thresholds"), where="")
    return thresholds


def run_buffeting(args) -> int:
    _check_subdivisions(args)
    _check_use(args)
    _check_out(args)
    thresholds = _design_thresholds(args)
    workflow, buffeting = app.workflow, flutterlab.buffeting
    duration = workflow.parse_duration(args.duration)
    inputs = workflow.read_inputs(modes_file=args.modes, section_file=args.section, model_file=args.model,
                                  derivatives_file=args.derivatives, missing=args.missing, extrapolate=args.extrapolate,
                                  n_modes=MODEL_BUFFETING_MODES)
    wind = workflow.read_wind_inputs(args.wind, args.coefficients, args.incidence, B=inputs.modes.B_ref)
    modes = workflow.buffeting_inputs(inputs, wind, args.continuation)
    use = workflow.parse_use(args.use, modes.labels)
    workflow.check_nodes(modes, args.nodes)
    damping = workflow.modal_damping(inputs, modes, workflow.parse_damping(args.damping), use)
    result = buffeting.buffeting(modes, workflow.parse_speeds(args.speeds), wind=wind.turbulence,
                                 coefficients=wind.coefficients, admittance=args.admittance or wind.admittance,
                                 rho=args.rho, damping=damping, use=use, subdivisions=args.subdivisions)
    print("\n".join(workflow.describe_inputs(inputs, modes=modes)))
    if args.continuation == "quasi-steady" and any(not table.is_analytic for _, table, _ in
                                                    workflow.derivative_tables(inputs)):
        print("beyond the table's largest reduced velocity: the quasi-steady derivatives of the static coefficients")
    print("\n".join(workflow.describe_buffeting(result, wind, args.nodes, duration=duration)))
    if args.U_ref is not None:
        summary = buffeting.design_summary(modes, args.U_ref, factor=args.factor, thresholds=thresholds, use=use,
                                           rho=args.rho, damping=damping)
        print("design summary:")
        print("\n".join("  " + line for line in summary.lines()))
    if args.out:
        for path in workflow.write_buffeting_outputs(result, args.out, args.nodes, duration):
            print(f"wrote {path}")
    return 0


def run_report(args) -> int:
    _check_subdivisions(args)
    _check_use(args)
    _check_out(args)
    _design_thresholds(args)
    try:
        import ipykernel, jupytext, nbconvert, papermill  # noqa: F401, E401
    except ImportError as error:
        raise OSError(f"flutterlab report needs {error.name}: pip install 'flutterlab[report]'") from None

    path = app.html_report.write_report(
        modes_file=args.modes, section_file=args.section, model_file=args.model, derivatives_file=args.derivatives,
        use=args.use, rho=args.rho, damping=args.damping, missing=args.missing, extrapolate=args.extrapolate, K=args.K,
        strict=args.strict, output=args.output, title=args.title, notebook=args.notebook, results_dir=args.out,
        show_code=args.show_code, progress=not args.quiet, wind_file=args.wind,
        coefficients_file=args.coefficients, incidence=args.incidence, speeds=args.speeds, U_ref=args.U_ref,
        factor=args.factor, thresholds=args.thresholds, admittance=args.admittance,
        continuation=args.continuation, nodes=args.nodes, subdivisions=args.subdivisions, cluster=args.cluster,
        workers=args.workers, duration=app.workflow.parse_duration(args.duration))
    print(f"wrote {path}")
    return 0


def run_check(args) -> int:

    status = 0
    for name in args.files:
        try:
            print("\n".join(app.check.check_file(name, missing=args.missing, extrapolate=args.extrapolate)))
        except (FlutterlabError, OSError, ValueError) as error:
            message = _message(error)  # the file's name once, not again at the message's head
            print(f"{name}: INVALID: {message[len(name) + 2:] if message.startswith(f'{name}: ') else message}")
            status = EXIT_BAD_INPUT
    return status


def _message(error) -> str:
    if isinstance(error, OSError) and error.filename:
        return f"{error.filename}: {error.strerror or error}"
    return str(error)


def main(argv=None) -> int:
    """Entry point of the ``flutterlab`` console script and of ``python -m flutterlab``.

    Run on the process's own command line (``argv`` None), it sets one BLAS thread
    (:data:`BLAS_THREADS`) where the environment chooses none; that takes effect when numpy is first
    loaded, which in the console script is after this point.  Called with ``argv`` (a test, a
    notebook) it leaves the environment alone: worker processes started later inherit the caller's."""
    if argv is None and not any(name in os.environ for name in BLAS_THREADS):
        os.environ.update(BLAS_THREADS)
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            show_warnings_plainly()
            if getattr(args, "strict", False):
                warnings.simplefilter("error", FlutterlabWarning)
            return args.run(args)
    except BrokenPipeError:  # output piped into `head`: not an error of the run
        sys.stderr.close()
        return 0
    except (ValueError, OSError, UserWarning) as error:  # FlutterlabError is a ValueError: bad input, not a bug;
        # a FlutterlabWarning (a UserWarning) arrives here as an exception under --strict
        print(f"flutterlab {args.command}: error: {_message(error)}", file=sys.stderr)
        return EXIT_BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
