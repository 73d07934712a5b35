"""The ``flutterlab`` command: a flutter run, an HTML report, or a check of an input file.

::

    flutterlab flutter --modes MODES.json --derivatives FD.csv [--use V-S-1,T-S-1] [--rho 1.22] [--damping 0.003] [--out DIR]
    flutterlab flutter --model MODEL.json [--derivatives FD.csv] [--rho] [--damping] [--out DIR]
    flutterlab report  --modes MODES.json --derivatives FD.csv -o report.html
    flutterlab check   FD.csv | MODES.json | SECTION.json | MODEL.json ...

Relative paths are read from the current directory.  Bad input ends with the
flutterlab error message on stderr and exit status 1 (2 for a usage error), no traceback.
Imports are deferred to the command that needs them, so that a run starts fast.
"""

from __future__ import annotations

import argparse
import sys
import warnings

from ..errors import FlutterlabError, FlutterlabWarning
from .. import __version__
from ..defaults import AIR_DENSITY
from .html_report import write_report
from .workflow import analyse, check_file, describe_inputs, describe_result, read_inputs, write_outputs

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
                        help="modes to combine, comma-separated labels or 0-based indices (default: all)")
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


def _derivative_arguments(parser):
    parser.add_argument("--missing", choices=("error", "zero"), default="error",
                        help="derivative columns absent from the table: refuse the table (error, the default) "
                             "or take them as zero (zero: e.g. a table of the 8 usual H1-H4, A1-A4)")
    parser.add_argument("--extrapolate", choices=("raise", "hold", "linear"), default="raise",
                        help="beyond the table's measured K: refuse (raise, the default), hold the end values "
                             "(hold) or continue the end slopes (linear)")


EXAMPLES = """examples:
  flutterlab flutter --modes data/modes/full_bridge_modes.json --derivatives data/derivatives/bb3_derivatives.csv
  flutterlab flutter --section data/modes/section_model.json --derivatives data/derivatives/storebaelt_derivatives.csv --K 0.2,2,60
  flutterlab flutter --modes my_modes.json --derivatives eight_derivatives.csv --missing zero --use V-S-1,T-S-1 --out run/
  flutterlab flutter --model data/models/cantilever_airfoil.json --damping 0.005
  flutterlab check data/derivatives/bb3_derivatives.csv data/modes/full_bridge_modes.json
  flutterlab report --modes data/modes/full_bridge_modes.json --derivatives data/derivatives/bb3_derivatives.csv -o report.html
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
    flutter.set_defaults(run=run_flutter)

    report = command("report", "a self-contained HTML flutter report (executes a notebook)",
                     "flutterlab report --modes data/modes/full_bridge_modes.json "
                     "--derivatives data/derivatives/bb3_derivatives.csv -o report.html")
    _structure_arguments(report)
    report.add_argument("-o", "--output", required=True, metavar="REPORT.html", help="the HTML page to write")
    report.add_argument("--title", default="", help="title of the report (default: from the inputs)")
    report.add_argument("--notebook", metavar="FILE.ipynb", help="also keep the executed notebook here")
    report.add_argument("--out", metavar="DIR", help="also keep branches.csv, onsets.csv, participation.csv here")
    report.add_argument("--show-code", action="store_true", help="keep the code cells in the page")
    report.add_argument("--quiet", action="store_true", help="no progress bar")
    report.set_defaults(run=run_report)

    check = command("check", "read input files and say what they hold, or what is wrong",
                    "flutterlab check data/derivatives/bb3_derivatives.csv data/modes/full_bridge_modes.json")
    check.add_argument("files", nargs="+", metavar="FILE", help="derivative table (.csv), modes, section or model (.json)")
    _derivative_arguments(check)
    check.set_defaults(run=run_check)
    return parser


def _inputs(args):

    return read_inputs(modes_file=args.modes, section_file=args.section, model_file=args.model,
                       derivatives_file=args.derivatives, missing=args.missing, extrapolate=args.extrapolate)


def run_flutter(args) -> int:

    inputs = _inputs(args)
    result = analyse(inputs, use=args.use, rho=args.rho, damping=args.damping, K=args.K)
    print("\n".join(describe_inputs(inputs, result)))
    print("\n".join(describe_result(result)))
    if args.out:
        for path in write_outputs(result, args.out):
            print(f"wrote {path}")
    return 0


def run_report(args) -> int:
    try:
        import ipykernel, jupytext, nbconvert, papermill  # noqa: F401, E401
    except ImportError as error:
        raise OSError(f"flutterlab report needs {error.name}: pip install 'flutterlab[report]'") from None

    path = write_report(modes_file=args.modes, section_file=args.section, model_file=args.model,
                        derivatives_file=args.derivatives, use=args.use, rho=args.rho, damping=args.damping,
                        missing=args.missing, extrapolate=args.extrapolate, K=args.K, strict=args.strict,
                        output=args.output, title=args.title, notebook=args.notebook, results_dir=args.out,
                        show_code=args.show_code, progress=not args.quiet)
    print(f"wrote {path}")
    return 0


def run_check(args) -> int:

    status = 0
    for name in args.files:
        try:
            print("\n".join(check_file(name, missing=args.missing, extrapolate=args.extrapolate)))
        except (FlutterlabError, OSError, ValueError) as error:
            print(f"{name}: INVALID: {_message(error)}")
            status = EXIT_BAD_INPUT
    return status


def _message(error) -> str:
    if isinstance(error, OSError) and error.filename:
        return f"{error.filename}: {error.strerror or error}"
    return str(error)


def main(argv=None) -> int:
    """Entry point of the ``flutterlab`` console script and of ``python -m flutterlab``."""
    args = build_parser().parse_args(argv)
    try:
        with warnings.catch_warnings():
            _show_warnings_plainly()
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


def _show_warnings_plainly():
    """A warning on the console is one line, 'flutterlab: warning: ...', without the Python file and
    line that raised it (they mean nothing to a user of the command)."""
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"flutterlab: warning: {message}", file=sys.stderr if file is None else file)

    warnings.showwarning = show


if __name__ == "__main__":
    sys.exit(main())
