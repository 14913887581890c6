"""coscad: the COSCAD cam-follower dynamics model (reference implementation).

The functions run the same engine as the ``coscad`` command line and return
its JSON as Python objects (the same names, nesting and numbers, to the
bit), with traces and per-realisation criteria as read-only NumPy arrays.

A case is given as ``case`` (a TOML file path, a dict shaped like the JSON
``case`` object, or None for the thesis's basic data) plus ``sets`` (a dict
of dotted case keys to values, as ``--set KEY=VALUE`` takes them: numbers,
NumPy scalars, strings, booleans, lists or arrays of numbers), applied in
that order. ``coscad.keys()`` lists every key with its range and unit.

Bad input raises :class:`InputError` (a ``ValueError``) with the CLI's
message and its parts ``key``, ``expected``, ``got``; a failed integration
raises :class:`SolverError` (a ``RuntimeError``) with ``time_s``,
``cam_angle_deg`` and ``state``. Runs release the GIL, so Python threads
run cases in parallel; Ctrl-C (``KeyboardInterrupt``) stops a running call
within a few tens of milliseconds, and an exception raised by a
``progress`` callback stops it the same way and propagates. Importing the
module sets the CLI's memory policy for the process (glibc keeps freed
memory for the next run instead of returning it to the kernel).

Functions: simulate, theory, montecarlo, sweep, jump_speed, sensitivity,
validate, profile, lift_error, study, compare, plot, keys, data_dir.
"""

import csv as _csv
import io as _io
import operator as _operator
import os as _os

try:
    import numpy as _numpy
except ImportError as _error:  # the results are NumPy arrays: refuse now, not on the first call
    raise ImportError(
        "coscad needs NumPy, which this Python (" + __import__("sys").executable + ") cannot import: "
        + str(_error) + ". Install it (Debian: apt install python3-numpy) or use an interpreter that has it."
    ) from _error

from . import _coscad
from ._coscad import InputError, SolverError

__version__ = _coscad.__version__
__all__ = ["InputError", "SolverError", "Simulation", "MonteCarlo", "simulate", "theory", "montecarlo",
           "sweep", "jump_speed", "sensitivity", "validate", "profile", "lift_error", "study", "compare", "plot", "keys",
           "data_dir"]


def _input_error(key, expected, got):
    """An InputError with the CLI's message shape and its parts set."""
    error = InputError(f"{key}: expected {expected}, got {got}")
    error.key, error.expected, error.got = key, expected, got
    return error


def _is_bool(value):
    return isinstance(value, (bool, _numpy.bool_))


def _text(key, value):
    """A value as --set takes it (floats in shortest round-trip form)."""
    if _is_bool(value):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, _numpy.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return ",".join(_text(key, v) for v in value)
    try:
        return str(_operator.index(value))  # int, numpy.int64, ...
    except TypeError:
        pass
    try:
        return float.__repr__(float(value))  # float, numpy.float32, ...
    except (TypeError, ValueError):
        raise _input_error(f"--set: {key}", "a number, boolean, text or list of numbers",
                           f"a Python {type(value).__name__}") from None


def _inputs(case, sets):
    if sets is None:
        sets = {}
    if not isinstance(sets, dict):
        raise _input_error("sets", "a dict of case keys to values", f"a Python {type(sets).__name__}")
    assignments = [f"{k}={_text(k, v)}" for k, v in sets.items()]
    if case is None:
        return "", None, assignments
    if isinstance(case, (str, _os.PathLike)):
        path = _os.fspath(case)
        if not path:
            raise _input_error("case file ''", "a readable TOML file", "no such readable file")
        return path, None, assignments
    if isinstance(case, dict):
        return "", case, assignments
    raise _input_error("case", "a TOML file path, a dict of case keys or None", f"a Python {type(case).__name__}")


def _count(name, value, low):
    """An integer >= low: int or a NumPy integer (not a bool)."""
    try:
        if _is_bool(value):
            raise TypeError
        n = _operator.index(value)
    except TypeError:
        raise _input_error(name, f"an integer >= {low}", repr(value)) from None
    if n < low:
        raise _input_error(name, f"an integer >= {low}", repr(value))
    return n


def _number(name, value):
    """A real number: int, float or a NumPy scalar (not a bool)."""
    try:
        if _is_bool(value):
            raise TypeError
        return float(value)
    except (TypeError, ValueError):
        raise _input_error(name, "a number", repr(value)) from None


def _path(name, value):
    """'' for None, else the path as text."""
    if value is None:
        return ""
    if not isinstance(value, (str, _os.PathLike)):
        raise _input_error(name, "a file or folder path (str or os.PathLike) or None",
                           f"a Python {type(value).__name__}")
    return _os.fspath(value)


def _progress(progress):
    if progress is not None and not callable(progress):
        raise _input_error("progress", "a callable progress(done, total) or None",
                           f"a Python {type(progress).__name__}")
    return progress


def _read_only(arrays):
    for a in arrays.values():
        a.flags.writeable = False
    return arrays


def _csv_columns(text):
    """The columns of a coscad CSV ('#' lines, a header, rows): float arrays,
    or str arrays for a column that is not numeric."""
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    rows = list(_csv.reader(_io.StringIO("\n".join(lines))))
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    columns = {}
    for i, name in enumerate(header):
        cells = [row[i] if i < len(row) else "" for row in body]
        try:
            columns[name] = _numpy.array([float(c) if c else _numpy.nan for c in cells])
        except ValueError:
            columns[name] = _numpy.array(cells)
    return _read_only(columns)


class Simulation:
    """The result of :func:`simulate`.

    Attributes
    ----------
    json : dict
        ``coscad simulate --json``'s document.
    criteria, solver, case : dict
        Its parts: the performance criteria of the reported cycle, the
        solver's settings and work, the case as resolved.
    derived, events, flights
        Its parts when present (None otherwise): derived properties, the
        located events, the flights (contact lost and regained).
    trace : dict of str to numpy.ndarray
        The ``--csv`` columns by name, read-only float64 arrays over the
        output grid of the reported cycle (the text column ``segment`` as
        an array of str).
    """

    def __init__(self, document, trace):
        self.json = document
        self.trace = _read_only(trace)
        self.criteria = document["criteria"]
        self.solver = document["solver"]
        self.case = document["case"]
        self.derived = document.get("derived")
        self.events = document.get("events")
        self.flights = document.get("flights", (self.events or {}).get("flights"))

    def trace_frame(self):
        """The trace as a pandas DataFrame, one column per trace column
        (the same names and order, copies of the arrays).

        Raises
        ------
        ImportError
            When pandas cannot be imported (Debian: apt install python3-pandas).
        """
        try:
            import pandas
        except ImportError as error:
            raise ImportError("Simulation.trace_frame() needs pandas, which cannot be imported: "
                              f"{error}. Install it (Debian: apt install python3-pandas), "
                              "or use Simulation.trace, a dict of NumPy arrays.") from error
        return pandas.DataFrame({name: _numpy.array(column) for name, column in self.trace.items()})

    def __repr__(self):
        return f"<coscad.Simulation {self.case['program']['motion']} at {self.case['speed_rpm']} rpm>"


class MonteCarlo:
    """The result of :func:`montecarlo`.

    Attributes
    ----------
    json : dict
        ``coscad montecarlo --json``'s document (samples, seed, case,
        criteria, and refused when realisations were refused).
    criteria : dict
        Its statistics: per criterion (simulate's names and nesting)
        ``mean``, ``p2.5``, ``p50``, ``p97.5``.
    samples : dict of str to numpy.ndarray
        Each criterion's dotted name to a read-only array over the
        realisations (index order; booleans as 0/1).
    """

    def __init__(self, document, samples):
        self.json = document
        self.criteria = document["criteria"]
        self.samples = _read_only(samples)

    def __repr__(self):
        return f"<coscad.MonteCarlo {self.json['samples']} samples, seed {self.json['seed']}>"


def simulate(case=None, sets=None):
    """Simulate a case: ``coscad simulate --json`` and ``--csv`` in one.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        A TOML case file, a dict shaped like the JSON ``case`` object, or
        None for the thesis's basic data.
    sets : dict or None
        Dotted case keys to values, applied after ``case`` (as ``--set``).

    Returns
    -------
    Simulation
        ``json`` (the document), its parts ``criteria``, ``solver``,
        ``case``, ``derived``, ``events``, ``flights``, and ``trace`` (the
        CSV columns as read-only NumPy arrays; ``trace_frame()`` as pandas).

    Raises
    ------
    InputError
        A bad case key, value or file, or a cam that cannot be cut.
    SolverError
        The integration failed (with time_s, cam_angle_deg, state).
    KeyboardInterrupt
        Ctrl-C during the run.

    Warns
    -----
    RuntimeWarning
        RK4's step near its stability limit (before the run), as the CLI.
    """
    return Simulation(*_coscad.simulate(*_inputs(case, sets)))


def theory(case=None, sets=None):
    """The theoretical characteristics: ``coscad theory --json``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        A TOML case file, a dict shaped like the JSON ``case`` object, or None.
    sets : dict or None
        Dotted case keys to values, applied after ``case``.

    Returns
    -------
    dict
        Theoretical maxima, derived properties, natural and modal
        frequencies, ``segments`` (SVAJ extrema per segment), the rigid
        follower's margins, and the case.

    Raises
    ------
    InputError
        A bad case key, value or file.
    KeyboardInterrupt
        Ctrl-C during the call.
    """
    return _coscad.theory(*_inputs(case, sets))


def montecarlo(case=None, sets=None, samples=200, seed=1, threads=None, progress=None):
    """Criteria over lift-error realisations: ``coscad montecarlo --json``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        The case (its lift_error.mode simulated, inspection_sampled or inspection_like).
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    samples : int
        Realisations, >= 1 (a NumPy integer is accepted).
    seed : int
        Seed of the realisations, >= 0; realisation i takes a seed derived
        from it, so results do not depend on ``threads``.
    threads : int or None
        Worker threads; None or 0 for every core.
    progress : callable or None
        ``progress(done, total)``: realisations finished out of
        ``samples``, called on the calling thread with the GIL held as runs
        finish (values may be skipped when they come fast; the last call
        has done == total). An exception it raises stops the run and
        propagates.

    Returns
    -------
    MonteCarlo
        ``json``, ``criteria`` (mean, p2.5, p50, p97.5 of each criterion)
        and ``samples`` (each criterion over the realisations, NumPy).

    Raises
    ------
    InputError
        A bad case, a lift_error.mode without random realisations, or a bad
        samples, seed, threads or progress.
    SolverError
        A realisation's integration failed.
    KeyboardInterrupt
        Ctrl-C during the run (the engine's threads are stopped first).
    """
    samples = _count("samples", samples, 1)
    seed = _count("seed", seed, 0)
    threads = _count("threads", 0 if threads is None else threads, 0)
    return MonteCarlo(*_coscad.montecarlo(*_inputs(case, sets), samples, seed, threads, _progress(progress)))


def sweep(key, values, case=None, sets=None, samples=0, seed=1, threads=None, progress=None):
    """A sensitivity sweep: ``coscad sweep KEY=V1,V2,... --json``.

    Parameters
    ----------
    key : str
        The case key swept, e.g. ``"speed_rpm"``.
    values : list, tuple or numpy.ndarray
        Its values (numbers, NumPy scalars, text), at least one.
    case : str, os.PathLike, dict or None
        The base case.
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    samples : int
        0: one simulation per value; > 0: Monte Carlo statistics over this
        many realisations at each value (random lift error needed).
    seed : int
        Seed of the realisations (samples > 0), >= 0.
    threads : int or None
        Worker threads; None or 0 for every core.
    progress : callable or None
        ``progress(done, total)``: points finished out of the values
        (samples = 0), or realisations out of values x samples; called on
        the calling thread with the GIL held. An exception it raises stops
        the sweep and propagates.

    Returns
    -------
    dict
        ``key``, ``values`` and ``points``: per value ``value`` and
        ``criteria`` (or ``refused`` for a cam that cannot be cut); with
        samples, ``samples`` and ``seed``.

    Raises
    ------
    InputError
        A bad key, value, case, samples, seed, threads or progress.
    SolverError
        A point's integration failed.
    KeyboardInterrupt
        Ctrl-C during the sweep.
    """
    if isinstance(values, _numpy.ndarray):
        values = values.tolist()
    if not isinstance(values, (list, tuple)) or not values:
        raise _input_error(f"sweep: {key}", "a non-empty list of values", repr(values))
    samples = _count("samples", samples, 0)
    seed = _count("seed", seed, 0)
    threads = _count("threads", 0 if threads is None else threads, 0)
    return _coscad.sweep(*_inputs(case, sets), key, [_text(key, v) for v in values], samples, seed, threads,
                         _progress(progress))


def jump_speed(case=None, sets=None, resolution_rpm=1.0, progress=None):
    """The lowest speed that loses contact: ``coscad jump-speed --json``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        The case; the search starts at its speed_rpm.
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    resolution_rpm : float
        Width of the final bracket, rpm, > 0.
    progress : callable or None
        ``progress(done, total)``: simulations run and those known to be
        needed (total grows while the bracket is searched; done == total at
        the end); called on the calling thread with the GIL held. An
        exception it raises stops the search and propagates.

    Returns
    -------
    dict
        ``found``, ``onset_rpm``, ``no_jump_rpm``, ``segment`` (index,
        kind), ``lift_off_deg``, ``simulations`` (only found and
        simulations when no speed up to 100000 rpm jumps).

    Raises
    ------
    InputError
        A bad case, resolution_rpm or progress.
    SolverError
        An integration failed.
    KeyboardInterrupt
        Ctrl-C during the search.
    """
    return _coscad.jump_speed(*_inputs(case, sets), _number("resolution_rpm", resolution_rpm), _progress(progress))


def _names(what, names):
    """A list of names (keys or criteria): None, a str "A,B" or a sequence of str."""
    if names is None:
        return []
    if isinstance(names, str):
        names = names.split(",")
    if not isinstance(names, (list, tuple)) or not all(isinstance(n, str) and n for n in names):
        raise _input_error(what, "a list of names (str)", repr(names))
    return list(names)


def sensitivity(case=None, sets=None, keys=None, criteria=None, jump_speed=False, step=1e-3, jump_step=1e-2,
                keep_solver=False, threads=None, progress=None):
    """Derivatives and elasticities of the criteria: ``coscad sensitivity --json``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        The case.
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    keys : list of str, str "K1,K2" or None
        Numeric case keys; None: every physical key with a nonzero value.
    criteria : list of str, str or None
        Criteria by dotted name (``"contact_force_N.rise_max"``,
        ``"jump_onset_rpm"``); None: every numeric criterion.
    jump_speed : bool
        Include the jump onset (``jump_onset_rpm``).
    step, jump_step : float
        Relative steps h / x of the larger step, in (0, 0.1].
    keep_solver : bool
        Run on the case's solver instead of rk45 at rtol 1e-10.
    threads : int or None
        Worker threads; None or 0 for every core.
    progress : callable or None
        ``progress(done, total)``: perturbed runs (and onset searches)
        finished, on the calling thread with the GIL held.

    Returns
    -------
    dict
        ``solver``, ``keys`` (key, value, step), ``criteria`` (per name its
        ``value`` and ``keys``: derivative, error, elasticity, ..., sorted
        by |elasticity|), ``skipped`` and, with the jump onset,
        ``jump_onset_rpm``.

    Raises
    ------
    InputError
        An unknown or non-numeric key, a key whose value is 0, an unknown
        criterion, a bad step, case, threads or progress.
    SolverError
        An integration failed.
    KeyboardInterrupt
        Ctrl-C during the study.
    """
    threads = _count("threads", 0 if threads is None else threads, 0)
    return _coscad.sensitivity(*_inputs(case, sets), _names("keys", keys), _names("criteria", criteria),
                               bool(jump_speed), _number("step", step), _number("jump_step", jump_step),
                               bool(keep_solver), threads, _progress(progress))


def validate(suites=None, data=None, progress=None):
    """The validation checks: ``coscad validate --json`` without the wall time.

    Parameters
    ----------
    suites : str, list of str or None
        Suites to run (analytic, thesis, statistical, solvers); None: all.
    data : str, os.PathLike or None
        The data folder (its validation/ specs); None: :func:`data_dir`.
    progress : callable or None
        ``progress(done, total)``: tables checked out of those selected,
        called on the calling thread with the GIL held as each table
        starts and at the end. An exception it raises stops the run and
        propagates.

    Returns
    -------
    dict
        ``checks`` (a list of dicts: reference with provenance, computed
        value, tolerance with reason, verdict) and the counts ``passed``,
        ``failed``, ``explained``.

    Raises
    ------
    InputError
        An unknown suite, a missing data folder or a malformed spec.
    KeyboardInterrupt
        Ctrl-C during the run.
    """
    if isinstance(suites, str):
        suites = [suites]
    return _coscad.validate(list(suites or []), _path("data", data), _progress(progress))


def profile(case=None, sets=None, csv=None, svg=None, step_deg=0.1, roller_at_deg=0.0):
    """The cam for manufacture: ``coscad profile --csv FILE --svg FILE``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        The case (with a lift error: the machined surface).
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    csv : str, os.PathLike or None
        Where to write the CSV too (written whole or not at all).
    svg : str, os.PathLike or None
        Where to write the SVG drawing too.
    step_deg : float
        Cam-angle step, deg, in (0, 1], dividing 360.
    roller_at_deg : float
        Cam angle at which the SVG draws the roller, deg, in [0, 360).

    Returns
    -------
    dict
        ``columns`` (the CSV's columns as read-only NumPy arrays: pitch
        curve and surface coordinates in the cam's frame, radii of
        curvature, pressure angle per cam angle), ``csv`` and ``svg`` (the
        two files' text).

    Raises
    ------
    InputError
        A bad case, step_deg or roller_at_deg, or a file that cannot be written.
    """
    csv_text, svg_text = _coscad.profile(*_inputs(case, sets), _path("csv", csv), _path("svg", svg),
                                         _number("step_deg", step_deg), _number("roller_at_deg", roller_at_deg))
    return {"columns": _csv_columns(csv_text), "csv": csv_text, "svg": svg_text}


def lift_error(case=None, sets=None, csv=None, realisations=1):
    """Discrete lift-error realisations: ``coscad lift-error --csv FILE``.

    Parameters
    ----------
    case : str, os.PathLike, dict or None
        The case (its lift_error.mode simulated, inspection_sampled or inspection_like).
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    csv : str, os.PathLike or None
        Where to write the inspection CSV too (lift_error.file reads it).
    realisations : int
        Realisations, >= 1: one keeps the case's seed, several derive
        theirs from it as montecarlo does.

    Returns
    -------
    dict
        ``columns`` (cam angle, deg, and one error column, m, per
        realisation, read-only NumPy arrays) and ``csv`` (the file's text).

    Raises
    ------
    InputError
        A bad case, a lift_error.mode without realisations, a bad
        realisations, or a file that cannot be written.
    """
    realisations = _count("realisations", realisations, 1)
    text = _coscad.lift_error(*_inputs(case, sets), _path("csv", csv), realisations)
    return {"columns": _csv_columns(text), "csv": text}


def study(name, case=None, sets=None, samples=100, seed=1):
    """A numerical study: ``coscad study NAME --json``.

    Parameters
    ----------
    name : str
        solvers, convergence, step_table, ringing, jump_speed, precision,
        ratings, liftoff, surge_pairs, manufactured or table_rounding.
    case : str, os.PathLike, dict or None
        The case the study starts from.
    sets : dict or None
        Dotted case keys to values, applied after ``case``.
    samples : int
        Realisations (ratings and surge_pairs with lift error) or tables
        (table_rounding), >= 1.
    seed : int
        Seed of table_rounding's shifted tables, >= 0.

    Returns
    -------
    dict
        The study's JSON, as the CLI writes it.

    Raises
    ------
    InputError
        An unknown study, a bad case, samples or seed, or a cam that cannot be cut.
    SolverError
        An integration failed.
    KeyboardInterrupt
        Ctrl-C during the study.
    """
    if not isinstance(name, str):
        raise _input_error("study", "a study name (str)", f"a Python {type(name).__name__}")
    samples = _count("samples", samples, 1)
    seed = _count("seed", seed, 0)
    return _coscad.study(name, *_inputs(case, sets), samples, seed)


def compare(results_dir, report=None, benchmark=None, require_all=False):
    """Another tool's results scored against the benchmark kit: ``coscad compare``.

    Parameters
    ----------
    results_dir : str or os.PathLike
        The folder of results, NAME.csv or NAME.json per kit case
        (data/benchmark/README.md).
    report : str, os.PathLike or None
        A folder for report.html and report.md too.
    benchmark : str, os.PathLike or None
        The kit's folder; None: the data folder's benchmark/.
    require_all : bool
        Count a case without results as failed.

    Returns
    -------
    dict
        ``checks``, ``passed``, ``failed``, ``explained`` and ``cases``
        (each kit case's summary), as ``coscad compare --json`` without
        the wall time.

    Raises
    ------
    InputError
        A missing benchmark or results folder.
    """
    if results_dir is None:
        raise _input_error("results_dir", "a folder of results", "None")
    return _coscad.compare(_path("results_dir", results_dir), _path("benchmark", benchmark),
                           _path("report", report), bool(require_all))


def plot(run, out):
    """The figures of one simulate run: ``coscad plot RUN.json --out DIR``.

    Parameters
    ----------
    run : str or os.PathLike
        The JSON of ``coscad simulate --json FILE --csv FILE`` (its
        trace_csv names the CSV, relative to the JSON's folder).
    out : str or os.PathLike
        The folder: out/figures/NAME.png and .svg, out/report.html.

    Returns
    -------
    str
        The path of out/report.html.

    Raises
    ------
    InputError
        A missing or unreadable run, or one without trace_csv.
    RuntimeError
        The figure script failed.
    """
    if run is None or out is None:
        raise _input_error("plot", "a run JSON path and an output folder", "None")
    _coscad.plot(_path("run", run), _path("out", out))
    return _os.path.join(_os.fspath(out), "report.html")


def keys():
    """Every case key.

    Returns
    -------
    list of dict
        ``name``, ``expected`` (range and unit), ``symbol`` (the thesis's)
        and ``default`` (the basic data's value; None for segment fields).
    """
    return _coscad.keys()


def data_dir():
    """The data folder the validation reads (COSCAD_DATA_DIR overrides).

    Returns
    -------
    str
        Its path.
    """
    return _coscad.data_dir()
