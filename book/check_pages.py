"""Render every page of the built book in headless Chromium; fail on a MathJax error or a page that scrolls sideways.

``python book/check_pages.py [book/_build/html] [--screenshots DIR]``

Each page is loaded with ``chromium --headless --dump-dom`` and a virtual-time budget long enough
for MathJax to typeset it; the DOM after typesetting is searched for MathJax's error marks
(``mjx-merror`` elements, ``merror`` in the assistive MathML, the text "Math input error") and for
TeX left untypeset.  Each page is also laid out 1280 px wide, and every code block, output,
table or equation wider than its box (a horizontal scroll bar) is reported with its first characters:
a reader at 1280 px must not need to scroll sideways.  With ``--screenshots`` each page is also saved as a PNG 1280 px wide, to look
at.  Exits 1 listing the pages and their errors; 0 when every page is clean.  Chromium is Debian's
``chromium`` package (``apt-get install chromium``).
"""

from __future__ import annotations

import argparse
import html
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

#: Marks of a MathJax error in the typeset DOM.
ERROR_MARKS = (re.compile(r"<mjx-merror\b[^>]*>(.*?)</mjx-merror>", re.S),
               re.compile(r"<merror\b[^>]*>(.*?)</merror>", re.S),
               re.compile(r"Math input error", re.S))
BUDGET_MS = 10000
WIDTH = 1280
#: Run in the page once MathJax has typeset it: the elements wider than their box, written into the DOM.
OVERFLOW_SCRIPT = """
<script>
window.addEventListener("load", function () {
  var ready = (window.MathJax && MathJax.startup && MathJax.startup.promise) || Promise.resolve();
  ready.then(function () {
    var wide = [];
    document.querySelectorAll("pre, div.highlight, div.output, div.cell_output, table, mjx-container[display='true'], div.math, "
                              + "div.pst-scrollable-table-container, div.table-wrapper").forEach(function (el) {
      var style = getComputedStyle(el);
      // inline boxes (inline math) have no width of their own: only boxes that can scroll count
      if (el.offsetParent !== null && el.clientWidth > 0 && el.scrollWidth > el.clientWidth + 2
          && (style.overflowX === "auto" || style.overflowX === "scroll")) {
        wide.push(el.tagName.toLowerCase() + ": " + (el.textContent || "").trim().replace(/\\s+/g, " ").slice(0, 70));
      }
    });
    if (document.documentElement.scrollWidth > window.innerWidth + 2) { wide.push("the page itself"); }
    var mark = document.createElement("pre");
    mark.id = "flutterlab-overflow";
    mark.textContent = JSON.stringify(wide);
    document.body.appendChild(mark);
  });
});
</script>
"""


def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    raise SystemExit("no chromium found: install Debian's package (apt-get install chromium)")


def _run(arguments, profile: Path) -> str:
    command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               f"--user-data-dir={profile}", f"--virtual-time-budget={BUDGET_MS}", *arguments]
    done = subprocess.run(command, capture_output=True, text=True, timeout=180)
    if done.returncode != 0:
        raise RuntimeError(f"chromium failed ({done.returncode}): {done.stderr[-500:]}")
    return done.stdout


def typeset_dom(page: Path, profile: Path) -> str:
    """The page's DOM after MathJax has run."""
    return _run(["--dump-dom", page.resolve().as_uri()], profile)


def errors_in(dom: str) -> list[str]:
    """MathJax's error messages in a typeset DOM (empty when the page is clean)."""
    found = []
    for mark in ERROR_MARKS:
        for match in mark.finditer(dom):
            text = re.sub(r"<[^>]+>", " ", match.group(1) if mark.groups else match.group(0))
            found.append(" ".join(html.unescape(text).split())[:200] or "MathJax error")
    return found


def probed_dom(page: Path, profile: Path) -> tuple[str, list[str]]:
    """One load of ``page`` 1280 px wide: its DOM after MathJax, and the elements wider than their box
    (measured by a script in a copy of the page, run once MathJax has typeset it)."""
    text = page.read_text(encoding="utf-8")
    if "</body>" not in text:  # a redirect, nothing to lay out
        return typeset_dom(page, profile), []
    probe = page.with_name(f".overflow-probe-{page.name}")
    head, tail = text.rsplit("</body>", 1)
    probe.write_text(head + OVERFLOW_SCRIPT + "</body>" + tail, encoding="utf-8")
    try:
        dom = _run([f"--window-size={WIDTH},900", "--dump-dom", probe.resolve().as_uri()], profile)
    finally:
        probe.unlink()
    found = re.search(r'<pre id="flutterlab-overflow"[^>]*>(.*?)</pre>', dom, re.S)  # the theme adds attributes
    if not found:
        return dom, ["the overflow probe did not run within the time budget"]
    return dom, [f"wider than the page at {WIDTH} px: {item}" for item in json.loads(html.unescape(found.group(1)))]


def screenshot(page: Path, target: Path, profile: Path, height: int = 6000) -> None:
    _run([f"--screenshot={target}", f"--window-size=1280,{height}", "--hide-scrollbars", page.resolve().as_uri()],
         profile)


def pages(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*.html")
                  if not {"_static", "_sources", "_images"} & set(p.relative_to(root).parts)
                  and p.name not in ("genindex.html", "search.html"))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", nargs="?", default=str(Path(__file__).resolve().parent / "_build" / "html"))
    parser.add_argument("--screenshots", help="also save a 1280 px wide PNG of each page here")
    parser.add_argument("--no-overflow", dest="overflow", action="store_false",
                        help="check MathJax only, not the width of the pages")
    args = parser.parse_args(argv)
    root = Path(args.root)
    found = pages(root)
    if not found:
        print(f"no pages under {root}: build the book first (make book)")
        return 1
    failures = {}
    with tempfile.TemporaryDirectory() as profile:
        for page in found:
            dom, wide = probed_dom(page, Path(profile)) if args.overflow else (typeset_dom(page, Path(profile)), [])
            if "MathJax" in dom and "mjx-container" not in dom and "\\(" in dom:
                failures[page] = ["MathJax did not typeset the page within the time budget"]
            errors = errors_in(dom) + wide
            if errors:
                failures.setdefault(page, []).extend(errors)
            if args.screenshots:
                Path(args.screenshots).mkdir(parents=True, exist_ok=True)
                screenshot(page, Path(args.screenshots) / f"{page.stem}.png", Path(profile))
            print(f"{'FAIL' if page in failures else 'ok  '} {page.relative_to(root)}")
    for page, errors in failures.items():
        print(f"\n{page.relative_to(root)}:")
        for error in errors:
            print(f"    {error}")
    print(f"\n{len(found)} pages, {len(failures)} with MathJax errors or content wider than {WIDTH} px")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
