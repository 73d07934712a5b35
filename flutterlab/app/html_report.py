"""``flutterlab report``: execute the report template with papermill and convert it to one HTML page.

The template is the notebook ``flutterlab/app/templates/flutter_report.md`` (MyST text, shipped
with the package; ``notebooks/flutter_report.md`` links to it).  It runs on an IPC kernel
started by this very interpreter (:class:`flutterlab._kernels.ThisPythonKernelManager`),
so no network and no installed kernel spec are needed.  The page is self-contained and
offline: figures are embedded as PNG, the style sheet is inlined, and nothing is loaded
from a CDN -- the report holds no mathematics that would need MathJax, and the
template's script tags for MathJax and require.js are dropped.
"""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

from ..defaults import PEAK_DURATION, SUBDIVISIONS
from ..errors import FlutterlabError
from .kernels import ThisPythonKernelManager
from .notebook import execute
from .workflow import check_nodes, parse_cluster, parse_K, parse_speeds, read_inputs, read_wind_inputs

TEMPLATE = Path(__file__).resolve().parent / "templates" / "flutter_report.md"


def _bad_input_names() -> set[str]:
    names, todo = {"ValueError", "OSError", "FileNotFoundError"}, [FlutterlabError]
    while todo:
        cls = todo.pop()
        names.add(cls.__name__)
        todo.extend(cls.__subclasses__())
    return names


def _execute(parameters, target, cwd, progress):
    from papermill.exceptions import PapermillExecutionError


    try:
        return execute(TEMPLATE, target, parameters, cwd=cwd, kernel_manager_class=ThisPythonKernelManager,
                       progress_bar=progress)
    except PapermillExecutionError as error:
        if error.ename in _bad_input_names():
            raise FlutterlabError(f"the report stopped in cell {error.exec_count}: {error.evalue}") from None
        raise


def to_html(notebook, show_code: bool = False) -> str:
    """One self-contained HTML page of an executed notebook (lab template, images embedded, no CDN)."""
    from nbconvert import HTMLExporter

    exporter = HTMLExporter(template_name="lab", embed_images=True, exclude_input=not show_code,
                            exclude_input_prompt=True, exclude_output_prompt=True)
    exporter.mathjax_url = ""
    exporter.require_js_url = ""
    body, _ = exporter.from_notebook_node(notebook)
    return _drop_remote_scripts(body)


def _drop_remote_scripts(html: str) -> str:
    """Without the scripts that would fetch from a CDN (MathJax, require.js, mermaid): the page is static."""

    scripts = re.compile(r"<script\b[^>]*>.*?</script>", re.S)
    remote = re.compile(r"https?://|\bsrc=\"\"|mathjax", re.I)
    return scripts.sub(lambda match: "" if remote.search(match.group(0)) else match.group(0), html)


def write_report(*, output, modes_file=None, section_file=None, model_file=None, derivatives_file=None,
                 use=None, rho=None, damping=None, title="", notebook=None, results_dir=None,
                 show_code=False, progress=True, missing="error", extrapolate="raise", K=None,
                 strict=False, wind_file=None, coefficients_file=None, incidence=0.0, speeds=None, U_ref=None,
                 factor=1.0, thresholds="0,0.005", admittance=None, continuation="quasi-steady",
                 nodes=None, subdivisions=SUBDIVISIONS, cluster=None, workers=None,
                 duration=PEAK_DURATION) -> Path:
    """Execute the template on these inputs and write the HTML page ``output``; returns its path.

    Paths are relative to the current directory.  The inputs are read once here first, so
    that bad input fails with its own message before a kernel starts.  ``notebook``: also
    keep the executed notebook; ``results_dir``: keep the CSV tables there.  ``wind_file`` (and the
    other buffeting arguments, as for ``flutterlab buffeting``; ``speeds`` a list or "15,30") adds the
    buffeting section and, with ``U_ref``, the design summary (``duration``: of its expected extremes, s).  ``cluster``, ``workers``: where a model's
    K sweep is solved (:func:`.workflow.parse_cluster`).
    """
    import nbformat



    inputs = read_inputs(modes_file=modes_file, section_file=section_file, model_file=model_file,
                         derivatives_file=derivatives_file, missing=missing, extrapolate=extrapolate)
    parse_K(K)  # a bad grid fails here, before a kernel starts
    parse_cluster(cluster, workers, inputs.kind)  # and so does a cluster that cannot work
    if isinstance(speeds, (list, tuple)):
        speeds = ",".join(str(U) for U in speeds)
    if wind_file:  # so do bad wind inputs
        read_wind_inputs(wind_file, coefficients_file, incidence,
                         B=inputs.modes.B_ref if inputs.modes is not None else None)
        if speeds:
            parse_speeds(speeds.replace(",", " ").split())
        if inputs.modes is not None:  # a model's deck nodes are known once its modes are, in the kernel
            check_nodes(inputs.modes, nodes if isinstance(nodes, (list, tuple)) else [nodes] if nodes else None)
    output = Path(output).resolve()
    parameters = {"modes_file": modes_file or "", "section_file": section_file or "",
                  "model_file": model_file or "", "derivatives_file": derivatives_file or "",
                  "use": use or "", "rho": rho, "damping": damping, "title": title or "",
                  "missing": missing, "extrapolate": extrapolate, "K": K or "", "strict": bool(strict),
                  "wind_file": wind_file or "", "coefficients_file": coefficients_file or "",
                  "incidence": float(incidence), "buffeting_speeds": speeds or "", "U_ref": U_ref, "factor": float(factor),
                  "thresholds": thresholds or "", "admittance": admittance or "", "continuation": continuation,
                  "nodes": ",".join(map(str, nodes)) if isinstance(nodes, (list, tuple)) else (nodes or ""),
                  "subdivisions": int(subdivisions), "cluster": cluster or "", "workers": workers,
                  "duration": float(duration)}
    with tempfile.TemporaryDirectory(prefix="flutterlab-report-") as scratch:
        scratch = Path(scratch)
        parameters["results_dir"] = str(Path(results_dir).resolve()) if results_dir else ""
        target = Path(notebook).resolve() if notebook else scratch / "flutter_report.ipynb"
        executed = _execute(parameters, target, scratch, progress)
    html = to_html(nbformat.from_dict(executed), show_code=show_code)
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(html, encoding="utf-8")
    return output
