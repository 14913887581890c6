#!/usr/bin/env python3
"""docs/api.md's code, compiled and run (ctest: docs_api).

The guide marks its code for this test with an HTML comment on the line
before a fence (invisible when the Markdown is rendered):

    <!-- project -->                  before the ```cmake block: the
                                      CMakeLists.txt of a user's project
    <!-- program NAME -->             before a ```cpp block: a whole program
    <!-- program NAME | coscad ARGS --> the same, whose numbers must be the
                                      CLI's: `coscad ARGS --json FILE` runs
                                      too, and every line the program prints
                                      as "PATH NUMBER" (PATH a dotted path
                                      into that JSON) must equal the JSON's
                                      number at PATH exactly; at least one
                                      such line is required.

Every ```cpp block must be a marked program, so no code in the guide goes
untested. The project block is the project's CMakeLists.txt verbatim (its
find_package(coscad) finds the build tree's package that tests/CMakeLists.txt
writes); the first program is its app.cc, and each program is added to it as
an executable of its NAME linked like `app`. Each program must build
(warnings are errors) and exit 0.
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys

MARK = re.compile(r"^<!--\s*(project|program)\s*(.*?)\s*-->\s*$")
FENCE = re.compile(r"^```(\w*)")


def fail(message):
    sys.exit("docs_api: " + message)


def blocks(path):
    """(kind, name, cli_args, language, code, line) for each fenced block."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        language, start = m.group(1), i
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        if j == len(lines):
            fail(f"{path}:{start + 1}: a code block without its closing fence")
        mark = MARK.match(lines[start - 1]) if start > 0 else None
        kind = name = None
        cli = []
        if mark:
            kind = mark.group(1)
            rest = mark.group(2)
            if kind == "program":
                head, _, tail = rest.partition("|")
                name = head.strip()
                if not re.fullmatch(r"[a-z][a-z0-9_]*", name or ""):
                    fail(f"{path}:{start}: program name '{name}' is not a lowercase identifier")
                tail = tail.strip()
                if tail:
                    words = shlex.split(tail)
                    if words[0] != "coscad":
                        fail(f"{path}:{start}: expected '| coscad ARGS', got '| {tail}'")
                    cli = words[1:]
        out.append((kind, name, cli, language, "\n".join(lines[start + 1:j]) + "\n", start + 1))
        i = j + 1
    return out


def resolve(node, path):
    """The JSON value at a dotted path whose parts may hold dots themselves
    ("p97.5"): the longest key that matches first."""
    if path == "":
        return node
    if isinstance(node, dict):
        for key in sorted(node, key=len, reverse=True):
            if path == key:
                return node[key]
            if path.startswith(key + "."):
                found = resolve(node[key], path[len(key) + 1:])
                if found is not None:
                    return found
        return None
    if isinstance(node, list):
        head, _, rest = path.partition(".")
        if head.isdigit() and int(head) < len(node):
            return resolve(node[int(head)], rest)
    return None


def run(command, cwd=None, what=None):
    p = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{what or ' '.join(command)} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p


def main():
    a = argparse.ArgumentParser()
    a.add_argument("--doc", required=True)
    a.add_argument("--work", required=True)
    a.add_argument("--package", required=True, help="folder of the build tree's coscadConfig.cmake")
    a.add_argument("--coscad", required=True)
    a.add_argument("--cmake", required=True)
    a.add_argument("--cxx", required=True)
    a.add_argument("--generator", required=True)
    a.add_argument("--build-type", default="Release")
    a.add_argument("--cxx-flags", default="")
    a.add_argument("--linker-flags", default="")
    a.add_argument("--launcher", default="")
    o = a.parse_args()

    found = blocks(o.doc)
    projects = [b for b in found if b[0] == "project"]
    programs = [b for b in found if b[0] == "program"]
    for kind, name, cli, language, code, line in found:
        if language == "cpp" and kind != "program":
            fail(f"{o.doc}:{line}: a ```cpp block not marked as a program (<!-- program NAME -->)")
        if kind == "program" and language != "cpp":
            fail(f"{o.doc}:{line}: program {name} is not a ```cpp block")
        if kind == "project" and language != "cmake":
            fail(f"{o.doc}:{line}: the project is not a ```cmake block")
    if len(projects) != 1:
        fail(f"{o.doc}: expected one <!-- project --> ```cmake block, found {len(projects)}")
    if not programs:
        fail(f"{o.doc}: no <!-- program NAME --> block")
    names = [b[1] for b in programs]
    if len(set(names)) != len(names) or "app" in names:
        fail(f"{o.doc}: program names must be unique and not 'app': {names}")

    src = os.path.join(o.work, "project")
    os.makedirs(src, exist_ok=True)
    cmake_lists = projects[0][4]
    cmake_lists += "\n# Added by tests/docs_api.py: every program of docs/api.md.\n"
    for kind, name, cli, language, code, line in programs:
        with open(os.path.join(src, name + ".cc"), "w", encoding="utf-8") as f:
            f.write(f"// docs/api.md line {line}: program {name}\n{code}")
        cmake_lists += (f"add_executable({name} {name}.cc)\n"
                        f"target_link_libraries({name} PRIVATE coscad::engine)\n")
    with open(os.path.join(src, "app.cc"), "w", encoding="utf-8") as f:
        f.write(programs[0][4])
    with open(os.path.join(src, "CMakeLists.txt"), "w", encoding="utf-8") as f:
        f.write(cmake_lists)

    build = os.path.join(o.work, "build")
    flags = (o.cxx_flags + " -Wall -Wextra -Wpedantic -Werror").strip()
    if "g++" in os.path.basename(o.cxx) or os.path.basename(o.cxx) in ("c++", "cc"):
        flags += " -Wno-restrict"  # GCC 12's false positives in libstdc++ (bug 105329), as the main build
    configure = [o.cmake, "-S", src, "-B", build, "-G", o.generator, f"-DCMAKE_BUILD_TYPE={o.build_type}",
                 f"-DCMAKE_CXX_COMPILER={o.cxx}", f"-DCMAKE_CXX_FLAGS={flags}",
                 f"-DCMAKE_EXE_LINKER_FLAGS={o.linker_flags}", f"-Dcoscad_DIR={o.package}"]
    if o.launcher:
        configure.append(f"-DCMAKE_CXX_COMPILER_LAUNCHER={o.launcher}")
    run(configure, what="configuring the guide's project")
    run([o.cmake, "--build", build, "-j2"], what="building the guide's programs")

    for kind, name, cli, language, code, line in programs:
        exe = os.path.join(build, name)
        p = subprocess.run([exe], cwd=o.work, capture_output=True, text=True)
        if p.returncode != 0:
            fail(f"program {name} (docs/api.md line {line}) exited {p.returncode}\n{p.stdout}\n{p.stderr}")
        if not cli:
            print(f"{name}: ran, exit 0")
            continue
        out_json = os.path.join(o.work, name + ".cli.json")
        run([o.coscad] + cli + ["--json", out_json], cwd=o.work)
        cli_result = json.load(open(out_json, encoding="utf-8"))
        compared = 0
        for text in p.stdout.splitlines():
            words = text.split()
            if len(words) != 2 or not re.fullmatch(r"[A-Za-z_][\w.]*", words[0]):
                continue
            try:
                printed = float(words[1])
            except ValueError:
                continue
            want = resolve(cli_result, words[0])
            if want is None or isinstance(want, (dict, list, str)):
                fail(f"program {name} printed '{text}', but `coscad {' '.join(cli)}` has no number at {words[0]}")
            if isinstance(want, bool):
                want = 1.0 if want else 0.0
            if printed != float(want):
                fail(f"program {name} printed {words[0]} = {words[1]}, `coscad {' '.join(cli)}` wrote {want!r}")
            compared += 1
        if compared == 0:
            fail(f"program {name} is compared with `coscad {' '.join(cli)}` but printed no 'PATH NUMBER' line:\n"
                 + p.stdout)
        print(f"{name}: exit 0, {compared} numbers equal to `coscad {' '.join(cli)}`'s")


if __name__ == "__main__":
    main()
