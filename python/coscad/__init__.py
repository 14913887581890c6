"""coscad: the COSCAD cam-follower dynamics model (reference implementation).

The functions run the same engine as the ``coscad`` command line and return
its JSON as Python objects (the same names, nesting and numbers, to the
bit), with traces and per-realisation criteria as NumPy arrays.

A case is given as ``case`` (a TOML file path, a dict shaped like the JSON
``case`` object, or None for the thesis's basic data) plus ``sets`` (a dict
of dotted case keys to values, as ``--set KEY=VALUE`` takes them: numbers,
strings, booleans, lists of numbers), applied in that order.

Bad input raises :class:`InputError` (a ``ValueError``) with the CLI's
message; a failed integration raises :class:`SolverError` (a
``RuntimeError``) naming the time, cam angle and state. Runs release the
GIL, so Python threads run cases in parallel. Importing the module sets
the CLI's memory policy for the process (glibc keeps freed memory for the
next run instead of returning it to the kernel; engine/process_memory.h).
"""

import os as _os

from . import _coscad
from ._coscad import InputError, SolverError

__version__ = _coscad.__version__
__all__ = ["InputError", "SolverError", "Simulation", "MonteCarlo", "simulate", "theory", "montecarlo",
           "sweep", "jump_speed", "validate", "keys", "data_dir"]


def _text(key, value):
    """A value as --set takes it (floats in shortest round-trip form)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return ",".join(_text(key, v) for v in value)
    if isinstance(value, int):
        return str(value)
    try:
        return float.__repr__(float(value))
    except (TypeError, ValueError):
        raise InputError(f"--set: {key}: expected a number, boolean, text or list of numbers, "
                         f"got a Python {type(value).__name__}") from None


def _inputs(case, sets):
    if sets is None:
        sets = {}
    if not isinstance(sets, dict):
        raise InputError(f"sets: expected a dict of case keys to values, got a Python {type(sets).__name__}")
    assignments = [f"{k}={_text(k, v)}" for k, v in sets.items()]
    if case is None:
        return "", None, assignments
    if isinstance(case, (str, _os.PathLike)):
        path = _os.fspath(case)
        if not path:
            raise InputError("case file '': expected a readable TOML file, got no such readable file")
        return path, None, assignments
    if isinstance(case, dict):
        return "", case, assignments
    raise InputError(f"case: expected a TOML file path, a dict of case keys or None, "
                     f"got a Python {type(case).__name__}")


class Simulation:
    """The result of :func:`simulate`.

    ``json`` is ``coscad simulate --json``'s document; ``criteria``,
    ``solver``, ``case``, ``derived``, ``events`` (and ``flights`` when the
    JSON has them) are its parts. ``trace`` maps the ``--csv`` column names
    to NumPy arrays (the text column ``segment`` to an array of str).
    """

    def __init__(self, document, trace):
        self.json = document
        self.trace = trace
        self.criteria = document["criteria"]
        self.solver = document["solver"]
        self.case = document["case"]
        self.derived = document.get("derived")
        self.events = document.get("events")
        self.flights = document.get("flights", (self.events or {}).get("flights"))

    def __repr__(self):
        return f"<coscad.Simulation {self.case['program']['motion']} at {self.case['speed_rpm']} rpm>"


class MonteCarlo:
    """The result of :func:`montecarlo`: ``json`` is ``coscad montecarlo
    --json``'s document (``criteria`` its statistics), ``samples`` maps each
    criterion's dotted name to a NumPy array over the realisations (index
    order; booleans as 0/1)."""

    def __init__(self, document, samples):
        self.json = document
        self.criteria = document["criteria"]
        self.samples = samples


def simulate(case=None, sets=None):
    """Simulate a case; the result as ``coscad simulate --json`` and ``--csv``."""
    return Simulation(*_coscad.simulate(*_inputs(case, sets)))


def theory(case=None, sets=None):
    """``coscad theory --json`` as a dict."""
    return _coscad.theory(*_inputs(case, sets))


def montecarlo(case=None, sets=None, samples=200, seed=1, threads=None):
    """``coscad montecarlo --json`` plus the realisations' criteria as arrays."""
    _check_count("samples", samples, 1)
    _check_count("seed", seed, 0)
    _check_count("threads", threads or 0, 0)
    return MonteCarlo(*_coscad.montecarlo(*_inputs(case, sets), samples, seed, threads or 0))


def sweep(key, values, case=None, sets=None, samples=0, seed=1, threads=None):
    """``coscad sweep KEY=V1,V2,... --json`` as a dict (``values`` a list)."""
    if not isinstance(values, (list, tuple)) or not values:
        raise InputError(f"sweep: {key}: expected a non-empty list of values, got {values!r}")
    _check_count("samples", samples, 0)
    _check_count("seed", seed, 0)
    _check_count("threads", threads or 0, 0)
    return _coscad.sweep(*_inputs(case, sets), key, [_text(key, v) for v in values], samples, seed,
                         threads or 0)


def jump_speed(case=None, sets=None, resolution_rpm=1.0):
    """``coscad jump-speed --json`` as a dict."""
    return _coscad.jump_speed(*_inputs(case, sets), float(resolution_rpm))


def validate(suites=None, data=None):
    """``coscad validate --json`` (without the wall time) as a dict: the
    checks as a list of dicts and the counts passed, failed, explained."""
    if isinstance(suites, str):
        suites = [suites]
    return _coscad.validate(list(suites or []), _os.fspath(data) if data else "")


def keys():
    """Every case key: dicts with name, expected (range and unit), symbol and
    default (the basic data's value; None for segment fields)."""
    return _coscad.keys()


def data_dir():
    """The data folder the validation reads (COSCAD_DATA_DIR overrides)."""
    return _coscad.data_dir()


def _check_count(name, value, low):
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise InputError(f"{name}: expected an integer >= {low}, got {value!r}")
