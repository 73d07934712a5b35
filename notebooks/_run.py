"""Execute a notebook with papermill on an IPC kernel: ``python notebooks/_run.py IN OUT [-p NAME VALUE ...]``.

``python notebooks/_run.py --defaults IN OUT`` runs it on its own parameters cell, with no cell
injected (``make book`` and ``make notebooks``: the notebook's defaults write the book's
``results/``). The notebooks run from this directory.
IN, OUT and every parameter ending in ``_file`` or ``_dir`` are paths relative to the
caller's working directory.  ``results_dir`` defaults to ``<OUT without .ipynb>_results/``
next to OUT.
Papermill's own command line does the same over TCP (see the README), without these
path conventions.
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

from flutterlab.app.notebook import execute, parameter_value  # noqa: E402


def main(argv):
    if argv[:1] == ["--defaults"]:
        if len(argv) != 3:
            raise SystemExit("usage: _run.py --defaults IN OUT")
        execute(argv[1], argv[2], None, cwd=HERE)
        return
    if len(argv) < 2:
        raise SystemExit("usage: _run.py IN OUT [-p NAME VALUE ...] | _run.py --defaults IN OUT")
    source, target, *rest = argv
    if len(rest) % 3 or any(flag != "-p" for flag in rest[::3]):
        raise SystemExit("usage: _run.py IN OUT [-p NAME VALUE ...] | _run.py --defaults IN OUT")
    parameters = {name: parameter_value(value) for name, value in zip(rest[1::3], rest[2::3])}
    execute(source, target, parameters, cwd=HERE)


if __name__ == "__main__":
    main(sys.argv[1:])
