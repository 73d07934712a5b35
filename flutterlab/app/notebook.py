"""Executing a parametrized notebook with papermill on an IPC kernel (``notebooks/_run.py``, ``flutterlab report``).

Conventions shared with the notebooks' ``parameters`` cells:

* a parameter whose name ends in ``_file`` or ``_dir`` holds a path; a relative path given
  by the caller is resolved against the caller's working directory (the notebook itself
  runs in ``notebooks/``, against which its own defaults are written);
* every notebook has a ``results_dir`` parameter, where it writes its CSV tables; when the
  caller names none, it is a folder next to the executed notebook, ``<name>_results/``
  (the book's ``results/`` only when asked for, as ``make book`` does).
"""

from __future__ import annotations

import json
from pathlib import Path

from .kernels import IPCKernelManager
#: Parameter names with these endings are paths.
PATH_SUFFIXES = ("_file", "_dir")


def parameter_value(text: str):
    """Numbers, true/false and null as such (as papermill's ``-p`` does), anything else as text."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def is_path_parameter(name: str) -> bool:
    return name.endswith(PATH_SUFFIXES)


def resolve_parameters(parameters: dict, base) -> dict:
    """``parameters`` with every relative path parameter made absolute against ``base``."""
    base = Path(base)
    out = {}
    for name, value in parameters.items():
        if is_path_parameter(name) and isinstance(value, str) and value:
            value = str((base / Path(value).expanduser()).resolve())
        out[name] = value
    return out


def default_results_dir(target) -> Path:
    """``<folder of target>/<stem of target>_results``: a user's run never overwrites the book's results/."""
    target = Path(target)
    return target.parent / f"{target.stem}_results"


def read_notebook(source):
    """A notebook from an .ipynb file or from its MyST text source (jupytext)."""
    source = Path(source)
    if source.suffix == ".md":
        import jupytext

        notebook = jupytext.read(source)
        notebook.metadata.setdefault("kernelspec", {"name": "python3", "display_name": "Python 3",
                                                    "language": "python"})
        return notebook
    import nbformat

    return nbformat.read(source, as_version=4)


def execute(source, target, parameters: dict | None, *, cwd, base=None, kernel_manager_class=None,
            progress_bar=False):
    """Execute ``source`` into ``target`` with papermill; returns the executed notebook.

    Path parameters are resolved against ``base`` (default: the current directory) and
    ``results_dir`` defaults to :func:`default_results_dir` of ``target``; the kernel runs
    in ``cwd``.  ``parameters=None`` runs the notebook on its own defaults with no injected
    cell (``make book``, ``make notebooks``: the committed notebook must hold exactly the
    cells of its text source, and its defaults write the book's ``results/``).
    """
    import papermill


    base = Path.cwd() if base is None else Path(base)
    target = (base / target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    if parameters is not None:
        parameters = dict(parameters)
        parameters.setdefault("results_dir", str(default_results_dir(target)))
        parameters = resolve_parameters(parameters, base)
    return papermill.execute_notebook(
        read_notebook(base / source), str(target), parameters=parameters, cwd=str(cwd),
        kernel_name="python3", progress_bar=progress_bar,
        kernel_manager_class=kernel_manager_class or IPCKernelManager)
