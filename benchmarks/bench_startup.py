"""Start-up of a one-shot command, ``flutterlab check TABLE.csv`` (issue 22; not a test).

A check reads one derivative table and prints what it holds, so nearly all of its time is the
interpreter's and its imports' start.  Its floor is what any numpy program pays before it does
anything, ``python -c "import numpy"``, measured in the same run: the two commands alternate,
``--runs`` times each (default 15), each in a fresh process, and the figures are the median and
the least wall time of each.  The difference is what flutterlab adds.  Then ``python -X importtime``
of one check lists the top-level imports that took longest, each with what it imports.

Run:  .venv/bin/python benchmarks/bench_startup.py [--runs 15] [TABLE.csv]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TABLE = ROOT / "data" / "derivatives" / "bb3_derivatives.csv"
#: The issue's target for a check's start, in seconds.
TARGET = 0.2
#: Modules listed from ``-X importtime``.
SHOWN = 10


def wall(command) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, cwd=ROOT)
    return time.perf_counter() - start


def top_level_imports(command, shown=SHOWN):
    """The ``shown`` imports at the top of ``-X importtime``'s tree (what the command's own modules and
    the interpreter's start import directly) with the largest cumulative time: (microseconds, name)."""
    err = subprocess.run([command[0], "-X", "importtime", *command[1:]], check=True, capture_output=True,
                         text=True, cwd=ROOT).stderr
    rows = []
    for line in err.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        _, cumulative, name = line[len("import time:"):].split("|")
        if not name[1:].startswith(" "):  # one space before a top-level name, more below it
            rows.append((int(cumulative), name.strip()))
    return sorted(rows, reverse=True)[:shown]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", nargs="?", default=str(TABLE))
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args(argv)
    python = sys.executable
    commands = {"floor: python -c 'import numpy'": [python, "-c", "import numpy"],
                "flutterlab check TABLE.csv": [python, "-m", "flutterlab", "check", args.table]}
    times = {label: [] for label in commands}
    for command in commands.values():  # a first run of each warms the file cache
        wall(command)
    for _ in range(args.runs):
        for label, command in commands.items():
            times[label].append(wall(command))
    print(f"{args.runs} runs of each, alternating ({python})")
    for label, values in times.items():
        print(f"  {label:<34} median {statistics.median(values):.3f} s, least {min(values):.3f} s")
    floor, check = (statistics.median(v) for v in times.values())
    print(f"  flutterlab adds {check - floor:.3f} s to the floor (medians); the check "
          f"{'meets' if check < TARGET else 'misses'} the target of {TARGET} s")
    print("the slowest top-level imports of one check, with what they import (-X importtime; 'site' holds an "
          "editable install's path hook):")
    for cumulative, name in top_level_imports(commands["flutterlab check TABLE.csv"]):
        print(f"  {cumulative / 1000:6.1f} ms  {name}")


if __name__ == "__main__":
    main()
