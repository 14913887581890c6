#!/usr/bin/env python3
"""The API reference (the `doc` target's Doxygen run) without warnings, and
with the headers' comments in it (ctest: docs_doxygen, label docs).

Runs Doxygen with the build's Doxyfile (build/docs/Doxyfile), its output
and warning log moved into WORK, then checks that
- the warning log is empty;
- every public header has its page, showing the first sentence of the
  header's leading comment (the comments are plain `//`: this is what
  docs/doxygen_filter.py is for);
- a member's trailing comment, a comment above a function, and text such
  as `<source>` in a comment are shown as written;
- the main page is docs/api.md.
"""
import argparse
import html
import os
import re
import subprocess
import sys


def fail(message):
    sys.exit("docs_doxygen: " + message)


def text_of(path):
    t = open(path, encoding="utf-8").read()
    t = re.sub(r"<script.*?</script>", " ", t, flags=re.S)
    t = re.sub(r"<[^>]+>", " ", t)
    return re.sub(r"\s+", " ", html.unescape(t))


def page_name(header):
    """Doxygen's file page for a header: run.h -> run_8h.html."""
    base = os.path.basename(header)
    return re.sub(r"_", "__", base).replace(".", "_8") + ".html"


def first_words(header, count=6):
    words = []
    for line in open(header, encoding="utf-8"):
        m = re.match(r"\s*//(.*)", line)
        if not m:
            break
        words += m.group(1).split()
        if len(words) >= count:
            break
    return " ".join(words[:count])


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--doxygen", required=True)
    a.add_argument("--doxyfile", required=True)
    a.add_argument("--source", required=True)
    a.add_argument("--work", required=True)
    a.add_argument("headers", nargs="+")
    o = a.parse_args()

    os.makedirs(o.work, exist_ok=True)
    log = os.path.join(o.work, "warnings.log")
    config = os.path.join(o.work, "Doxyfile")
    with open(config, "w", encoding="utf-8") as f:
        f.write(f"@INCLUDE = {o.doxyfile}\nOUTPUT_DIRECTORY = {o.work}\nWARN_LOGFILE = {log}\n")
    p = subprocess.run([o.doxygen, config], cwd=o.source, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"doxygen exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    warnings = open(log, encoding="utf-8").read().strip() if os.path.exists(log) else ""
    if warnings:
        fail("Doxygen warned on the public headers:\n" + warnings)

    out = os.path.join(o.work, "html")
    for header in o.headers:
        page = os.path.join(out, page_name(header))
        if not os.path.exists(page):
            fail(f"no page {page} for {header}")
        want = first_words(os.path.join(o.source, header)).replace("`", "")
        shown = text_of(page)
        # Doxygen shows an escaped character as itself.
        if want and re.sub(r"\s", "", want) not in re.sub(r"\s", "", shown):  # tags split the text
            fail(f"{header}: its leading comment ('{want} ...') is not on its page {page}")

    checks = [
        ("structcoscad_1_1SimulationResult.html", "the reported cycle, one per grid point"),  # trailing comment
        ("run_8h.html", "simulate(resolve(c)): throws InputError for a bad case as well"),  # above a function
        ("namespacecoscad.html", '("<source>: <key>: expected ..., got ...")'),  # text that looks like HTML
        ("montecarlo_8h.html", "One run's numeric criteria by dotted name"),
        ("index.html", "One header brings in the public API"),  # docs/api.md
    ]
    for name, text in checks:
        path = os.path.join(out, name)
        if not os.path.exists(path):
            fail(f"no page {path}")
        if re.sub(r"\s", "", text) not in re.sub(r"\s", "", text_of(path)):
            fail(f"{name}: expected to show '{text}'")
    print(f"Doxygen: no warnings; {len(o.headers)} header pages with their comments; {len(checks)} renderings checked")


if __name__ == "__main__":
    main()
