"""The package's shape: the layers of ARCHITECTURE.md, no import cycles, no stale names.

Read from the source (tests/import_graph.py); nothing here imports the package's modules except
to check that the names ARCHITECTURE.md gives exist.
"""

import importlib
import json
import re
import subprocess
import sys
import warnings

import pytest

from import_graph import ROOT, build, strongly_connected

#: The layers of ARCHITECTURE.md, lowest first; a module may import its own layer or lower ones.
LAYERS = [
    ["flutterlab.errors", "flutterlab.conventions", "flutterlab.defaults", "flutterlab._validate",
     "flutterlab._moved", "flutterlab.cluster"],
    ["flutterlab.symbolic", "flutterlab._generated"],
    ["flutterlab.derivatives", "flutterlab.aero", "flutterlab.wind"],
    ["flutterlab.modes"],
    ["flutterlab.fem"],
    ["flutterlab.flutter", "flutterlab.sensitivity", "flutterlab.buffeting"],
    ["flutterlab.uncertainty"],
    ["flutterlab.app"],
    ["flutterlab.paper"],
    ["flutterlab.__main__"],
]
#: What may be imported inside a function: optional or heavy dependencies of single features.
LAZY_ALLOWED = ("matplotlib", "tqdm", "distributed", "dask", "papermill", "nbconvert", "nbformat", "jupytext",
                "IPython", "ipykernel")
#: And, in the derivative tables' package only, the heavy libraries of its interpolation and its
#: DataFrame views: `flutterlab check table.csv` reads a table without them, which made its start
#: about four times faster (issue 22; tests/test_cli.py checks what that command imports).  In the
#: command's workflow, the buffeting run's modules (and through them scipy.interpolate), which
#: `flutterlab flutter` does not use (issue 23; tests/test_cli.py checks that command's imports too).  In
#: `flutterlab check`, the wind readers (scipy.interpolate), for a wind file or a coefficient table only.
LAZY_FOR_FAST_START = {"flutterlab.derivatives": ("pandas", "scipy.interpolate", "scipy.special"),
                       "flutterlab.app.workflow": ("flutterlab.buffeting", "flutterlab.wind", "flutterlab.flutter.pk"),
                       "flutterlab.app.check": ("flutterlab.wind",)}
ARCHITECTURE = ROOT / "ARCHITECTURE.md"
#: Where users read module names: each name there must exist (and not be a forwarded old one).
DOCUMENTS = [ARCHITECTURE, ROOT / "README.md", *sorted((ROOT / "book").glob("*.md")), ROOT / "data" / "README.md"]


def layer_of(module: str) -> int:
    for index, members in enumerate(LAYERS):
        if any(module == m or module.startswith(m + ".") for m in members):
            return index
    raise AssertionError(f"{module} is in no layer of tests/test_architecture.py (and ARCHITECTURE.md)")


@pytest.fixture(scope="module")
def graph():
    return build()


def test_every_module_has_a_layer(graph):
    for module in graph.modules:
        if module != "flutterlab":
            layer_of(module)


def test_no_import_runs_upward(graph):
    upward = [(a, b) for a, b in graph.with_function_imports().edges
              if a != "flutterlab" and layer_of(b) > layer_of(a)]
    assert upward == []


def test_the_package_itself_imports_only_the_foundation(graph):
    """``import flutterlab`` stays cheap: its names are loaded on first use."""
    assert {b for a, b in graph.edges if a == "flutterlab"} <= set(LAYERS[0])


def test_no_cycles_even_through_imports_inside_functions(graph):
    assert strongly_connected(graph.with_function_imports()) == []


def test_imports_inside_functions_are_only_optional_heavy_dependencies(graph):
    def allowed(module, target):
        fast_start = [name for package, names in LAZY_FOR_FAST_START.items()
                      if module == package or module.startswith(package + ".") for name in names]
        return target.split(".")[0] in LAZY_ALLOWED or any(target == n or target.startswith(n + ".") for n in fast_start)

    lazy = [(module, target, line) for module, target, line in graph.function_imports if not allowed(module, target)]
    assert lazy == []


def test_the_tool_knows_nothing_of_the_paper(graph):
    paper = layer_of("flutterlab.paper")
    users = {a for a, b in graph.with_function_imports().edges if b.startswith("flutterlab.paper")}
    assert {layer_of(a) for a in users} <= {paper, layer_of("flutterlab.__main__")}


def _named_in(documents):
    text = "\n".join(path.read_text() for path in documents)
    paths = set(re.findall(r"\bflutterlab/[\w/]*\w(?:\.\w+)?/?", text))
    dotted = set(re.findall(r"\bflutterlab(?:\.[A-Za-z_]\w*)+", text))
    return sorted(paths), sorted(dotted)


def test_every_path_in_architecture_exists():
    paths, _ = _named_in([ARCHITECTURE])
    assert paths, "ARCHITECTURE.md names no module"
    assert [p for p in paths if not (ROOT / p).exists()] == []


@pytest.mark.parametrize("document", DOCUMENTS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_module_name_in_the_documentation_exists(document):
    paths, dotted = _named_in([document])
    assert [p for p in paths if not (ROOT / p).exists()] == []
    missing = []
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # an old, forwarded name counts as stale
        for name in dotted:
            parts = name.split(".")
            for cut in range(len(parts), 0, -1):
                try:
                    obj = importlib.import_module(".".join(parts[:cut]))
                    break
                except ImportError:
                    continue
            try:
                for attribute in parts[cut:]:
                    obj = getattr(obj, attribute)
            except AttributeError:
                missing.append(name)
            except Warning as warning:
                missing.append(f"{name} ({warning})")
    assert missing == []


def test_old_module_paths_forward_with_a_warning_that_names_the_new_one():
    """Each old path, imported in a fresh interpreter, works, warns, and names its new home."""
    from flutterlab._moved import MOVED

    script = ("import importlib, json, warnings\n"
              "from flutterlab._moved import MOVED\n"
              "seen = {}\n"
              "for old in MOVED:\n"
              "    with warnings.catch_warnings(record=True) as caught:\n"
              "        warnings.simplefilter('always')\n"
              "        module = importlib.import_module(old)\n"
              "    seen[old] = [type(w.message).__name__ + ': ' + str(w.message) for w in caught] + [bool(dir(module))]\n"
              "print(json.dumps(seen))\n")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    seen = json.loads(result.stdout)
    for old, new in MOVED.items():
        *messages, has_names = seen[old]
        assert has_names and any(m.startswith("FlutterlabDeprecationWarning") and new in m for m in messages), old
