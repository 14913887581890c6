"""The type stubs (coscad/__init__.pyi, with py.typed beside it) against the
module: the same public names both ways, and every function's and method's
parameters (names, order, kinds, defaults) as inspect.signature gives them
from the real module. mypy's stubtest checks the same, and the types'
shapes, when Debian's mypy is installed (scripts/install-deps)."""

import ast
import importlib.util
import inspect
import pathlib
import subprocess
import sys

import pytest

import coscad

PACKAGE = pathlib.Path(coscad.__file__).parent
STUB = PACKAGE / "__init__.pyi"


def stub_tree(text=None):
    return ast.parse(STUB.read_text() if text is None else text)


def stub_public(tree):
    """Public top-level names of the stub: functions, classes, annotated names."""
    names = {}
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names[node.name] = node
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names[node.target.id] = node
        elif isinstance(node, ast.Assign):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    names[target.id] = node
    return {k: v for k, v in names.items() if not k.startswith("_") or k == "__all__"}


def stub_parameters(function):
    """(name, kind, default) of an ast function, default as a Python value."""
    a = function.args
    positional = a.posonlyargs + a.args
    defaults = [inspect.Parameter.empty] * (len(positional) - len(a.defaults)) + [ast.literal_eval(d) for d in a.defaults]
    out = [(p.arg, inspect.Parameter.POSITIONAL_OR_KEYWORD, d) for p, d in zip(positional, defaults)]
    if a.vararg:
        out.append((a.vararg.arg, inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.empty))
    for p, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((p.arg, inspect.Parameter.KEYWORD_ONLY, inspect.Parameter.empty if d is None else ast.literal_eval(d)))
    if a.kwarg:
        out.append((a.kwarg.arg, inspect.Parameter.VAR_KEYWORD, inspect.Parameter.empty))
    return out


def runtime_parameters(function):
    return [(p.name, p.kind, p.default) for p in inspect.signature(function).parameters.values()]


def differences(tree):
    """Every way the stub and the module disagree, as text (empty: none)."""
    found = []
    public = stub_public(tree)
    stub_all = public.get("__all__")
    runtime_public = {n for n, v in vars(coscad).items() if not n.startswith("_") and not inspect.ismodule(v)}
    stub_names = set(public) - {"__all__"}
    if set(coscad.__all__) != runtime_public:
        found.append(f"module: __all__ {sorted(coscad.__all__)} != public names {sorted(runtime_public)}")
    for name in sorted(runtime_public - stub_names):
        found.append(f"{name}: in the module, not in the stub")
    for name in sorted(stub_names - runtime_public):
        found.append(f"{name}: in the stub, not in the module")
    if stub_all is None or ast.literal_eval(stub_all.value) != coscad.__all__:
        found.append("__all__: the stub's differs from the module's")
    for name in sorted(stub_names & runtime_public):
        node, obj = public[name], getattr(coscad, name)
        if isinstance(node, ast.FunctionDef):
            if not inspect.isfunction(obj):
                found.append(f"{name}: a function in the stub, a {type(obj).__name__} in the module")
            elif stub_parameters(node) != runtime_parameters(obj):
                found.append(f"{name}: stub {stub_parameters(node)} != module {runtime_parameters(obj)}")
        elif isinstance(node, ast.ClassDef):
            if not inspect.isclass(obj):
                found.append(f"{name}: a class in the stub, not in the module")
                continue
            bases = [ast.unparse(b) for b in node.bases]
            if [b.__name__ for b in obj.__bases__] != (bases or ["object"]):
                found.append(f"{name}: bases {bases} != {[b.__name__ for b in obj.__bases__]}")
            methods = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
            runtime_methods = {n for n, v in vars(obj).items() if inspect.isfunction(v)
                               and (not n.startswith("_") or n == "__init__")} - {"__repr__"}
            if obj.__module__ == "coscad._coscad":  # the exceptions: no Python methods of their own
                runtime_methods = set()
            if set(methods) - {"__init__"} != runtime_methods - {"__init__"}:
                found.append(f"{name}: methods {sorted(methods)} != {sorted(runtime_methods)}")
            for m in sorted(set(methods) & runtime_methods):
                if stub_parameters(methods[m]) != runtime_parameters(getattr(obj, m)):
                    found.append(f"{name}.{m}: stub {stub_parameters(methods[m])} != module "
                                 f"{runtime_parameters(getattr(obj, m))}")
            attributes = [n.target.id for n in node.body if isinstance(n, ast.AnnAssign)]
            for a in attributes:
                if obj.__module__ == "coscad._coscad":
                    if not hasattr(obj, a):
                        found.append(f"{name}.{a}: in the stub, not on the exception class")
                elif a not in inspect.getsource(obj.__init__):
                    found.append(f"{name}.{a}: in the stub, never set by __init__")
    return found


def test_stub_and_marker_sit_beside_the_module():
    assert STUB.is_file() and (PACKAGE / "py.typed").is_file()
    assert pathlib.Path(coscad._coscad.__file__).parent == PACKAGE


def test_stub_matches_the_module():
    assert differences(stub_tree()) == []


def test_the_comparison_sees_a_wrong_stub():
    text = STUB.read_text()
    renamed = text.replace("def simulate(case:", "def simulate(kase:")
    assert renamed != text and any("simulate" in d for d in differences(stub_tree(renamed)))
    dropped = "\n".join(line for line in text.splitlines() if not line.startswith("def plot("))
    assert any(d.startswith("plot: in the module") for d in differences(stub_tree(dropped)))
    default = text.replace("samples: _Count = 200", "samples: _Count = 100")
    assert default != text and any(d.startswith("montecarlo") for d in differences(stub_tree(default)))


@pytest.mark.skipif(importlib.util.find_spec("mypy") is None, reason="mypy is not installed (Debian: mypy)")
def test_mypy_stubtest_finds_no_issue():
    p = subprocess.run([sys.executable, "-m", "mypy.stubtest", "coscad"], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
