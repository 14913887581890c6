#!/usr/bin/python3
"""Draw the validation report's figures from its traces.

Usage:
    python3 reports/make_figures.py DIR
    python3 reports/make_figures.py --self-test DIR

DIR is a report folder (the one `coscad validate --report DIR` writes).  The
script reads DIR/traces/index.json, a JSON list of figure descriptions:

    {"name": "NAME", "title": "...", "kind": KIND, "csv": "traces/NAME.csv"}

with KIND one of "acceleration", "contact_force", "torque_speed",
"lift_error", "svaj", "spring_margin", "contact_stress" (cam-angle plots of
one cycle from a `coscad simulate --csv` trace; "csv" is relative to DIR), or

    {"name": "NAME", "title": "...", "kind": "sweep", "x_label": "...",
     "x": [numbers], "series": [{"label": "...", "y": [numbers],
                                 "axis": "left" | "right"}, ...]}

The cam-angle kinds read these columns (besides cam_angle_deg and segment):

    acceleration    theoretical_accel_m_per_s2, follower_accel_m_per_s2
    contact_force   contact_force_N, pressure_angle_deg (the force axis
                    always includes 0, with a line at 0)
    torque_speed    cam_torque_N_m, cam_speed_rad_per_s
    lift_error      lift_error_m
    svaj            theoretical_lift_m, theoretical_velocity_m_per_s,
                    theoretical_accel_m_per_s2, theoretical_jerk_m_per_s3:
                    four panels, lift (mm), velocity, acceleration and jerk
                    (time derivatives at the nominal speed); 900 x 900 px
    spring_margin   spring_force_N, spring_required_force_N, spring_margin
                    (may be empty where the required force is <= 0): the two
                    forces, and the margin (spring over required force) with
                    its minimum and a line at 1; 900 x 700 px
    contact_stress  contact_stress_Pa, drawn in MPa with its maximum

Optional keys: "cycle" (integer; adds "CYCLE - N" at the top right, as in the
thesis's Figs. 6.1-6.32), "size" ("small" draws 600 x 330 px, for the joint
suite's best-realisation figures shown side by side; "tall" 900 x 900 px and
"double" 900 x 700 px, the defaults of svaj and spring_margin), for "sweep" "y_label" /
"y_label_right" (axis labels; by default the labels of the series on that
axis), for the cam-angle kinds "flights" (a list of [lift-off, re-contact] cam
angles in degrees, the follower's flights of `coscad simulate`'s JSON, drawn as
hatched bands; a flight across the wrap, re-contact below lift-off, is drawn in
two parts), "segments" (a list of {"start_deg", "end_deg", "kind", "label"}:
the program's segments to shade, kind dwell/rise/return choosing the colour and
label the text; without it the runs of the trace's segment column are shaded),
"breaks" (a list of cam angles in degrees, the acceleration breaks found in
lift tables, drawn as dotted vertical lines), and "svg" (true: also write
DIR/figures/NAME.svg).

It writes DIR/figures/NAME.png (900 x 500 px, 100 dpi, unless "size" or the
kind says otherwise) for each entry, and DIR/traces/drawn.json: for each
figure its name, kind, title, size in px, shaded segments, breaks, number of
flights and, per panel, the y label, the y-axis limits and the least and
greatest value of each curve as drawn (in the axis unit), so that a test can
check what a figure shows without reading pixels.  All
inputs are read and checked before any figure is drawn; on a missing or
malformed input it prints one line "make_figures: error: FILE: problem" and
exits 1 (2 for a usage error).  Each PNG is written to a temporary file in
DIR/figures and renamed into place, so no half-written PNG is left.  The output
is byte-for-byte the same for the same input.

--self-test DIR fabricates synthetic traces and an index.json with one figure of
each kind in DIR, draws them (twice, to check the output is deterministic),
checks each PNG, checks that malformed inputs are rejected, and exits 0 on
success.

Needs python3-matplotlib (and python3-numpy, which it pulls in) from Debian.
"""

import csv
import io
import json
import math
import os
import re
import struct
import sys
import tempfile
import textwrap

PROG = "make_figures"

# The python3 first on PATH may not be Debian's (e.g. a pyenv shim) and then
# has no Debian python3-matplotlib: run again under /usr/bin/python3.
try:
    import matplotlib
except ImportError:
    _debian = "/usr/bin/python3"
    if (os.environ.get("COSCAD_MAKE_FIGURES_REEXEC") != "1"
            and os.path.realpath(sys.executable) != os.path.realpath(_debian)
            and os.access(_debian, os.X_OK)):
        os.environ["COSCAD_MAKE_FIGURES_REEXEC"] = "1"
        os.execv(_debian, [_debian, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write(f"{PROG}: error: python module matplotlib not found for "
                     f"{sys.executable} (install Debian package python3-matplotlib)\n")
    sys.exit(1)

matplotlib.use("Agg")
matplotlib.rcdefaults()  # ignore any user matplotlibrc: same output everywhere
matplotlib.rcParams.update({
    "svg.hashsalt": "coscad",
    "path.simplify": True,
    "axes.grid": False,
    "font.family": "DejaVu Sans",
})

import numpy as np  # noqa: E402  (python3-matplotlib depends on python3-numpy)
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MultipleLocator, ScalarFormatter  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402

FIG_SIZE_IN = (9.0, 5.0)
SMALL_FIG_SIZE_IN = (6.0, 3.3)
SIZES = {"normal": FIG_SIZE_IN, "small": SMALL_FIG_SIZE_IN, "tall": (9.0, 9.0), "double": (9.0, 7.0)}
DPI = 100
PNG_METADATA = {"Software": None}  # no version string, no timestamp
SVG_METADATA = {"Date": None, "Creator": None}

CAM_KINDS = ("acceleration", "contact_force", "torque_speed", "lift_error", "svaj", "spring_margin",
             "contact_stress")
KINDS = CAM_KINDS + ("sweep",)

# Columns each cam-angle kind reads (besides cam_angle_deg and segment).
KIND_COLUMNS = {
    "acceleration": ("theoretical_accel_m_per_s2", "follower_accel_m_per_s2"),
    "contact_force": ("contact_force_N", "pressure_angle_deg"),
    "torque_speed": ("cam_torque_N_m", "cam_speed_rad_per_s"),
    "lift_error": ("lift_error_m",),
    "svaj": ("theoretical_lift_m", "theoretical_velocity_m_per_s", "theoretical_accel_m_per_s2",
             "theoretical_jerk_m_per_s3"),
    "spring_margin": ("spring_force_N", "spring_required_force_N", "spring_margin"),
    "contact_stress": ("contact_stress_Pa",),
}
# Columns that may be empty (read as NaN, a gap in the curve): the margin
# where the required force is <= 0 (no force is needed there).
MAY_BE_EMPTY = ("spring_margin",)
# The size of a kind when the entry names none: four and two stacked panels.
KIND_SIZES = {"svaj": "tall", "spring_margin": "double"}
# A title longer than this many characters is wrapped (a 900 px figure at
# 12 pt holds about 90 beside "CYCLE - N").
TITLE_WRAP = 90

SEGMENT_COLOURS = {"dwell": "#9e9e9e", "rise": "#4c9be8", "return": "#f0a04b"}
OTHER_SEGMENT_COLOUR = "#b39ddb"
SEGMENT_ALPHA = 0.10

PRIMARY = "#1f4e99"
FLIGHT_COLOUR = "#c51b7d"
SECONDARY = "#b2182b"
BREAK_COLOUR = "#1b7837"
ZERO_COLOUR = "#404040"

NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")


class InputError(Exception):
    """A missing or malformed input: str() is 'FILE: problem'."""

    def __init__(self, path, problem):
        super().__init__(f"{path}: {problem}")


# --------------------------------------------------------------------------
# Reading and checking inputs


def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _load_index(root):
    index_path = os.path.join(root, "traces", "index.json")
    try:
        with open(index_path, "r", encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise InputError(index_path, "file not found")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(index_path, f"cannot read: {e}")
    try:
        index = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(index_path, f"malformed JSON: {e.msg} at line {e.lineno} column {e.colno}")
    if not isinstance(index, list):
        raise InputError(index_path, "expected a JSON list of figure objects")
    return index_path, index


def _check_entry(index_path, i, entry, seen):
    where = f"entry {i}"
    if not isinstance(entry, dict):
        raise InputError(index_path, f"{where}: expected an object")
    for key in ("name", "title", "kind"):
        if not isinstance(entry.get(key), str):
            raise InputError(index_path, f"{where}: missing or non-string \"{key}\"")
    name = entry["name"]
    where = f"entry {i} (\"{name}\")"
    if not NAME_RE.match(name) or name in (".", ".."):
        raise InputError(index_path, f"{where}: name must be letters, digits, '_', '.', '-' (no path)")
    if name in seen:
        raise InputError(index_path, f"{where}: duplicate name")
    seen.add(name)
    kind = entry["kind"]
    if kind not in KINDS:
        raise InputError(index_path, f"{where}: unknown kind \"{kind}\" (expected one of {', '.join(KINDS)})")
    if "cycle" in entry and not (isinstance(entry["cycle"], int) and not isinstance(entry["cycle"], bool)):
        raise InputError(index_path, f"{where}: \"cycle\" must be an integer")
    if "size" in entry and entry["size"] not in SIZES:
        raise InputError(index_path, f"{where}: \"size\" must be one of {', '.join(SIZES)}, "
                                     f"not {json.dumps(entry['size'])}")
    flights = entry.get("flights", [])
    if not isinstance(flights, list) or not all(
            isinstance(f, list) and len(f) == 2 and all(_is_number(a) and 0 <= a <= 360 for a in f) for f in flights):
        raise InputError(index_path, f"{where}: \"flights\" must be a list of [lift-off, re-contact] "
                                     f"cam angles in 0..360 deg")
    if "svg" in entry and not isinstance(entry["svg"], bool):
        raise InputError(index_path, f"{where}: \"svg\" must be true or false")
    breaks = entry.get("breaks", [])
    if not isinstance(breaks, list) or not all(_is_number(b) and 0 <= b <= 360 for b in breaks):
        raise InputError(index_path, f"{where}: \"breaks\" must be a list of cam angles in 0..360 deg, "
                                     f"not {json.dumps(breaks)}")
    if "segments" in entry:
        segments = entry["segments"]
        if not isinstance(segments, list) or not segments:
            raise InputError(index_path, f"{where}: \"segments\" must be a non-empty list of "
                                         f"{{\"start_deg\", \"end_deg\", \"kind\", \"label\"}}")
        for k, g in enumerate(segments):
            gw = f"{where}: segments[{k}]"
            if not isinstance(g, dict):
                raise InputError(index_path, f"{gw}: expected an object")
            lo, hi = g.get("start_deg"), g.get("end_deg")
            if not (_is_number(lo) and _is_number(hi) and 0 <= lo < hi <= 360):
                raise InputError(index_path, f"{gw}: expected start_deg < end_deg in 0..360 deg, "
                                             f"got {json.dumps(lo)}, {json.dumps(hi)}")
            for key in ("kind", "label"):
                if not isinstance(g.get(key), str):
                    raise InputError(index_path, f"{gw}: missing or non-string \"{key}\"")
    return where


def _check_sweep(index_path, where, entry):
    if not isinstance(entry.get("x_label"), str):
        raise InputError(index_path, f"{where}: missing or non-string \"x_label\"")
    for key in ("y_label", "y_label_right"):
        if key in entry and not isinstance(entry[key], str):
            raise InputError(index_path, f"{where}: \"{key}\" must be a string")
    x = entry.get("x")
    if not isinstance(x, list) or not x:
        raise InputError(index_path, f"{where}: \"x\" must be a non-empty list of numbers")
    for j, v in enumerate(x):
        if not _is_number(v):
            raise InputError(index_path, f"{where}: x[{j}] is not a finite number: {json.dumps(v)}")
    series = entry.get("series")
    if not isinstance(series, list) or not series:
        raise InputError(index_path, f"{where}: \"series\" must be a non-empty list")
    out = []
    for k, s in enumerate(series):
        sw = f"{where}: series[{k}]"
        if not isinstance(s, dict):
            raise InputError(index_path, f"{sw}: expected an object")
        if not isinstance(s.get("label"), str):
            raise InputError(index_path, f"{sw}: missing or non-string \"label\"")
        axis = s.get("axis", "left")
        if axis not in ("left", "right"):
            raise InputError(index_path, f"{sw}: \"axis\" must be \"left\" or \"right\", not {json.dumps(axis)}")
        y = s.get("y")
        if not isinstance(y, list):
            raise InputError(index_path, f"{sw}: \"y\" must be a list of numbers")
        if len(y) != len(x):
            raise InputError(index_path, f"{sw}: \"y\" has {len(y)} values but \"x\" has {len(x)}")
        for j, v in enumerate(y):
            if not _is_number(v):
                raise InputError(index_path, f"{sw}: y[{j}] is not a finite number: {json.dumps(v)}")
        out.append({"label": s["label"], "axis": axis, "y": np.asarray(y, dtype=float)})
    return {"x": np.asarray(x, dtype=float), "series": out}


def _resolve_csv(root, index_path, where, entry):
    rel = entry.get("csv")
    if not isinstance(rel, str) or not rel:
        raise InputError(index_path, f"{where}: missing or non-string \"csv\"")
    if os.path.isabs(rel):
        raise InputError(index_path, f"{where}: \"csv\" must be relative to the report folder: {rel}")
    path = os.path.normpath(os.path.join(root, rel))
    root_abs = os.path.abspath(root)
    if os.path.commonpath([os.path.abspath(path), root_abs]) != root_abs:
        raise InputError(index_path, f"{where}: \"csv\" points outside the report folder: {rel}")
    return path


def _read_cam_csv(path, kind):
    """Read a `coscad simulate --csv` trace; return columns sorted by cam angle."""
    needed = ("cam_angle_deg", "segment") + KIND_COLUMNS[kind]
    try:
        f = open(path, "r", encoding="utf-8", newline="")
    except FileNotFoundError:
        raise InputError(path, "file not found")
    except OSError as e:
        raise InputError(path, f"cannot read: {e}")
    with f:
        try:
            reader = csv.reader(f)
            header = next(reader, None)
            if header is None:
                raise InputError(path, "empty file (no header)")
            header = [h.strip() for h in header]
            missing = [c for c in needed if c not in header]
            if missing:
                raise InputError(path, f"missing column(s) {', '.join(missing)} needed for kind \"{kind}\"")
            col = {c: header.index(c) for c in needed}
            numeric = [c for c in needed if c != "segment"]
            values = {c: [] for c in numeric}
            segments = []
            for row in reader:
                line = reader.line_num
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue  # blank line
                if len(row) != len(header):
                    raise InputError(path, f"line {line}: {len(row)} fields, header has {len(header)}")
                for c in numeric:
                    text = row[col[c]].strip()
                    if not text and c in MAY_BE_EMPTY:
                        values[c].append(math.nan)
                        continue
                    try:
                        v = float(text)
                    except ValueError:
                        v = None
                    if v is None or not math.isfinite(v):
                        raise InputError(path, f"line {line}: column {c}: not a finite number: {text!r}")
                    values[c].append(v)
                seg = row[col["segment"]].strip()
                if not seg:
                    raise InputError(path, f"line {line}: column segment: empty")
                segments.append(seg)
        except csv.Error as e:
            raise InputError(path, f"malformed CSV: {e}")
        except UnicodeDecodeError as e:
            raise InputError(path, f"not UTF-8 text: {e}")
    if len(segments) < 2:
        raise InputError(path, "fewer than 2 data rows")
    angle = np.asarray(values["cam_angle_deg"])
    if angle.min() < -1e-9 or angle.max() > 360 + 1e-9:
        raise InputError(path, f"column cam_angle_deg: values outside 0..360 "
                               f"({angle.min():g} .. {angle.max():g})")
    # One cycle in time order starts just before 360 deg and wraps: sort by
    # angle (stable) so each curve runs 0..360 without a jump back.
    order = np.argsort(angle, kind="stable")
    data = {c: np.asarray(values[c])[order] for c in numeric}
    data["segment"] = [segments[i] for i in order]
    return data


def load_all(root):
    """Read and check index.json and every trace it names; return the jobs."""
    index_path, index = _load_index(root)
    jobs = []
    seen = set()
    for i, entry in enumerate(index):
        where = _check_entry(index_path, i, entry, seen)
        job = {"name": entry["name"], "title": entry["title"], "kind": entry["kind"],
               "cycle": entry.get("cycle"), "size": entry.get("size", KIND_SIZES.get(entry["kind"], "normal")),
               "flights": entry.get("flights", []), "svg": entry.get("svg", False),
               "breaks": entry.get("breaks", []),
               "segments": [(g["start_deg"], g["end_deg"], g["kind"], g["label"]) for g in entry["segments"]]
               if "segments" in entry else None}
        if entry["kind"] == "sweep":
            job.update(_check_sweep(index_path, where, entry))
            job["x_label"] = entry["x_label"]
            job["y_label"] = entry.get("y_label")
            job["y_label_right"] = entry.get("y_label_right")
        else:
            path = _resolve_csv(root, index_path, where, entry)
            job["data"] = _read_cam_csv(path, entry["kind"])
        jobs.append(job)
    return jobs


# --------------------------------------------------------------------------
# Drawing


def _new_figure(size="normal", rows=1):
    fig = Figure(figsize=SIZES[size], dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    if rows == 1:
        return fig, fig.add_subplot(1, 1, 1)
    axes = fig.subplots(rows, 1, sharex=True)
    return fig, list(axes)


def _plain_numbers(ax):
    for axis in (ax.xaxis, ax.yaxis):
        fmt = ScalarFormatter(useOffset=False)
        axis.set_major_formatter(fmt)


def _title(ax, job):
    small = job.get("size") == "small"
    title = job["title"]
    if not small and len(title) > TITLE_WRAP:
        title = "\n".join(textwrap.wrap(title, TITLE_WRAP))
    ax.set_title(title, loc="left", fontsize=8 if small else 12)
    if job.get("cycle") is not None and not small:  # a small figure's title says it all
        ax.set_title(f"CYCLE - {job['cycle']}", loc="right", fontsize=10)


def _segment_runs(angle, segments):
    """[(start_deg, end_deg, kind, label)] of contiguous segments, bounds at midpoints."""
    runs = []
    start_i = 0
    n = len(segments)
    for i in range(1, n + 1):
        if i == n or segments[i] != segments[start_i]:
            lo = 0.0 if start_i == 0 else 0.5 * (angle[start_i - 1] + angle[start_i])
            hi = 360.0 if i == n else 0.5 * (angle[i - 1] + angle[i])
            runs.append((lo, hi, segments[start_i], segments[start_i]))
            start_i = i
    return runs


def _job_segments(job):
    """The segments to shade: the entry's, else the runs of the trace's segment column."""
    if job.get("segments"):
        return job["segments"]
    d = job["data"]
    return _segment_runs(d["cam_angle_deg"], d["segment"])


def _cam_axes(ax, job, small=False, labels=True, xlabel=True):
    """Cam-angle x axis, light grid and shaded segments; return legend patches."""
    ax.set_xlim(0.0, 360.0)
    ax.xaxis.set_major_locator(MultipleLocator(60 if small else 30))
    ax.xaxis.set_minor_locator(MultipleLocator(10))
    if xlabel:
        ax.set_xlabel("cam angle (deg)")
    ax.grid(True, which="major", color="#d0d0d0", linewidth=0.6)
    ax.set_axisbelow(True)
    trans = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
    seen = []
    previous = None
    for lo, hi, kind, label in _job_segments(job):
        colour = SEGMENT_COLOURS.get(kind, OTHER_SEGMENT_COLOUR)
        ax.axvspan(lo, hi, facecolor=colour, alpha=SEGMENT_ALPHA, linewidth=0, zorder=0)
        if kind == previous:  # two segments of one kind meet: the shading alone would hide it
            ax.axvline(lo, color=SEGMENT_COLOURS.get(kind, OTHER_SEGMENT_COLOUR), linewidth=1.0, zorder=0.2)
        previous = kind
        if labels and hi - lo >= 20.0:
            ax.text(0.5 * (lo + hi), 0.985, label, transform=trans, ha="center", va="top",
                    fontsize=8 if len(label) * 5.5 < (hi - lo) * 2.2 else 6.5, color="#707070",
                    style="italic", zorder=1)
        if kind not in seen:
            seen.append(kind)
    return [Patch(facecolor=SEGMENT_COLOURS.get(s, OTHER_SEGMENT_COLOUR), alpha=0.35,
                  edgecolor="none", label=s) for s in seen]


def _flight_bands(ax, flights, legend=True):
    """Hatched bands over the follower's flights; return a legend patch if any."""
    for lift_off, recontact in flights:
        parts = [(lift_off, recontact)] if recontact >= lift_off else [(lift_off, 360.0), (0.0, recontact)]
        for lo, hi in parts:
            ax.axvspan(lo, hi, facecolor="none", edgecolor=FLIGHT_COLOUR, hatch="///", linewidth=0, zorder=0.5)
    if not flights or not legend:
        return []
    return [Patch(facecolor="none", edgecolor=FLIGHT_COLOUR, hatch="///", label="flight (contact lost)")]


def _break_lines(ax, breaks, legend=True):
    """Dotted vertical lines at the acceleration breaks; return a legend handle if any."""
    for b in breaks:
        ax.axvline(b, color=BREAK_COLOUR, linestyle=":", linewidth=1.2, zorder=1.5)
    if not breaks or not legend:
        return []
    return [Line2D([], [], color=BREAK_COLOUR, linestyle=":", linewidth=1.2,
                   label="acceleration break (lift table)")]


def _include_zero(ax):
    """Y axis from below 0 (or the least value) to above the greatest, with a line at 0."""
    lo, hi = ax.get_ylim()
    ax.axhline(0.0, color=ZERO_COLOUR, linewidth=0.8, zorder=1.8)
    pad = 0.04 * (max(hi, 0.0) - min(lo, 0.0))
    ax.set_ylim(min(lo, -pad), max(hi, pad))


def _legend(ax, handles, small=False):
    """One-row legend under the plot, so it never hides a curve."""
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.14 if small else -0.11),
                    ncol=min(len(handles), 6), fontsize=7 if small else 9, frameon=False,
                    handlelength=1.5 if small else 2.5, columnspacing=0.8 if small else 1.5)
    leg.set_zorder(10)


def _legend_below(fig, ax, handles, ncol=6):
    """The legend of a figure of stacked panels, a fixed distance under the lowest
    panel (below its tick labels and cam-angle label, whatever the panel's height)."""
    below = mtransforms.offset_copy(ax.transAxes, fig=fig, x=0.0, y=-34.0, units="points")
    leg = ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below,
                    ncol=min(len(handles), ncol), fontsize=9, frameon=False, handlelength=2.5, columnspacing=1.5)
    leg.set_zorder(10)


def _small_text(ax):
    """Axis labels and tick labels of a small figure."""
    for axis in (ax.xaxis, ax.yaxis):
        axis.label.set_size(8)
    ax.tick_params(labelsize=7)


def _twin(ax, small=False):
    ax2 = ax.twinx()
    _plain_numbers(ax2)
    if small:
        _small_text(ax2)
    return ax2


def _range(values):
    """[least, greatest] of the finite values, or None."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return [float(v.min()), float(v.max())] if v.size else None


def draw(job):
    """The figure of one job, and its record for drawn.json."""
    kind = job["kind"]
    rows = {"svaj": 4, "spring_margin": 2}.get(kind, 1)
    fig, axes = _new_figure(job.get("size", "normal"), rows)
    ax = axes[0] if rows > 1 else axes
    panels = []  # (axis, side, [(label, values drawn)])

    def panel(target, series, side="left"):
        panels.append((target, side, series))

    for a_ in (axes if rows > 1 else [axes]):
        _plain_numbers(a_)
    _title(ax, job)
    record = {"name": job["name"], "kind": kind, "title": job["title"],
              "size_px": [int(round(SIZES[job.get("size", "normal")][0] * DPI)),
                          int(round(SIZES[job.get("size", "normal")][1] * DPI))]}
    if kind == "sweep":
        _draw_sweep(ax, job, panel)
    elif kind == "svaj":
        _draw_svaj(fig, axes, job, panel)
    elif kind == "spring_margin":
        _draw_spring_margin(fig, axes, job, panel)
    else:
        _draw_cam(ax, job, panel)
    if kind != "sweep":
        record["segments"] = [[float(lo), float(hi), k] for lo, hi, k, _ in _job_segments(job)]
        record["breaks"] = [float(b) for b in job.get("breaks", [])]
        record["flights"] = len(job.get("flights", []))
    record["panels"] = [{"axis": side, "y_label": target.get_ylabel(),
                         "y_limits": [float(v) for v in target.get_ylim()],
                         "series": [{"label": label, "range": _range(values)} for label, values in series]}
                        for target, side, series in panels]
    return fig, record


def _draw_cam(ax, job, panel):
    """The one-panel cam-angle kinds."""
    kind = job["kind"]
    d = job["data"]
    a = d["cam_angle_deg"]
    small = job.get("size") == "small"
    if small:
        _small_text(ax)
    bands = _cam_axes(ax, job, small) + _flight_bands(ax, job["flights"])

    def legend(target, handles):
        _legend(target, handles, small)

    if kind == "acceleration":
        h1, = ax.plot(a, d["follower_accel_m_per_s2"], "-", color=PRIMARY, linewidth=1.2,
                      label="follower acceleration")
        h2, = ax.plot(a, d["theoretical_accel_m_per_s2"], "--", color=SECONDARY, linewidth=1.2,
                      label="theoretical acceleration")
        ax.set_ylabel("acceleration (m/s\u00b2)")
        panel(ax, [(h1.get_label(), d["follower_accel_m_per_s2"]),
                   (h2.get_label(), d["theoretical_accel_m_per_s2"])])
        legend(ax, [h1, h2] + bands + _break_lines(ax, job["breaks"]))
    elif kind == "contact_force":
        h1, = ax.plot(a, d["contact_force_N"], "-", color=PRIMARY, linewidth=1.2,
                      label="contact force")
        ax.set_ylabel("contact force (N)", color=PRIMARY)
        _include_zero(ax)  # a designer reads the force against 0 (contact lost)
        ax2 = _twin(ax, small)
        h2, = ax2.plot(a, d["pressure_angle_deg"], "--", color=SECONDARY, linewidth=1.2,
                       label="pressure angle")
        ax2.set_ylabel("pressure angle (deg)", color=SECONDARY)
        panel(ax, [(h1.get_label(), d["contact_force_N"])])
        panel(ax2, [(h2.get_label(), d["pressure_angle_deg"])], "right")
        legend(ax2, [h1, h2] + bands)
    elif kind == "torque_speed":
        rpm = d["cam_speed_rad_per_s"] * 60.0 / (2.0 * math.pi)
        h1, = ax.plot(a, d["cam_torque_N_m"], "-", color=PRIMARY, linewidth=1.2,
                      label="cam torque")
        ax.set_ylabel("cam torque (N m)", color=PRIMARY)
        ax2 = _twin(ax, small)
        h2, = ax2.plot(a, rpm, "--", color=SECONDARY, linewidth=1.2, label="cam speed")
        ax2.set_ylabel("cam speed (rpm)", color=SECONDARY)
        panel(ax, [(h1.get_label(), d["cam_torque_N_m"])])
        panel(ax2, [(h2.get_label(), rpm)], "right")
        legend(ax2, [h1, h2] + bands)
    elif kind == "lift_error":
        mm = d["lift_error_m"] * 1000.0
        h1, = ax.plot(a, mm, "-", color=PRIMARY, linewidth=1.2, label="lift error")
        ax.set_ylabel("lift error (mm)")
        panel(ax, [(h1.get_label(), mm)])
        legend(ax, [h1] + bands)
    elif kind == "contact_stress":
        mpa = d["contact_stress_Pa"] * 1e-6
        i = int(np.argmax(mpa))
        h1, = ax.plot(a, mpa, "-", color=PRIMARY, linewidth=1.2,
                      label=f"contact stress (max {mpa[i]:.4g} MPa at {a[i]:.1f} deg)")
        ax.plot([a[i]], [mpa[i]], "o", color=SECONDARY, markersize=4)
        ax.set_ylabel("contact stress (MPa)")
        _include_zero(ax)
        panel(ax, [("contact stress", mpa)])
        legend(ax, [h1] + bands)


def _stacked_axes(axes, job):
    """Shaded segments (labelled on the top panel) and the cam-angle axis on the lowest."""
    bands = []
    for k, target in enumerate(axes):
        patches = _cam_axes(target, job, labels=(k == 0), xlabel=(k == len(axes) - 1))
        if k == 0:
            bands = patches
    return bands


def _draw_svaj(fig, axes, job, panel):
    """Lift, velocity, acceleration and jerk of the program (theoretical)."""
    d = job["data"]
    a = d["cam_angle_deg"]
    bands = _stacked_axes(axes, job)
    rows = (("theoretical_lift_m", 1000.0, "lift", "lift (mm)", "mm"),
            ("theoretical_velocity_m_per_s", 1.0, "velocity", "velocity (m/s)", "m/s"),
            ("theoretical_accel_m_per_s2", 1.0, "acceleration", "acceleration (m/s\u00b2)", "m/s\u00b2"),
            ("theoretical_jerk_m_per_s3", 1.0, "jerk", "jerk (m/s\u00b3)", "m/s\u00b3"))
    breaks = []
    for k, (target, (column, scale, name, ylabel, unit)) in enumerate(zip(axes, rows)):
        y = d[column] * scale
        target.plot(a, y, "-", color=PRIMARY, linewidth=1.2)
        target.set_ylabel(ylabel)
        lo, hi = _range(y) or [0.0, 0.0]
        # the extremes a designer reads, above each panel on the right
        target.set_title(f"{name}: min {lo:.4g}, max {hi:.4g} {unit}", loc="right", fontsize=8)
        if name != "lift":
            _include_zero(target)
        breaks = _break_lines(target, job["breaks"], legend=(k == 0)) or breaks
        panel(target, [(name, y)])
    _legend_below(fig, axes[-1], bands + breaks)


def _draw_spring_margin(fig, axes, job, panel):
    """The return spring's force against the force it must supply, and their ratio."""
    d = job["data"]
    a = d["cam_angle_deg"]
    top, bottom = axes
    bands = _stacked_axes(axes, job)
    flights = _flight_bands(top, job["flights"])
    _flight_bands(bottom, job["flights"], legend=False)
    spring, required = d["spring_force_N"], d["spring_required_force_N"]
    h1, = top.plot(a, spring, "-", color=PRIMARY, linewidth=1.2, label="spring force")
    h2, = top.plot(a, required, "--", color=SECONDARY, linewidth=1.2, label="required spring force")
    short = spring < required
    handles = [h1, h2]
    if short.any():
        top.fill_between(a, spring, required, where=short, color=SECONDARY, alpha=0.25, linewidth=0)
        handles.append(Patch(facecolor=SECONDARY, alpha=0.25, label="spring force below required"))
    top.set_ylabel("force (N)")
    _include_zero(top)
    panel(top, [(h1.get_label(), spring), (h2.get_label(), required)])

    m = d["spring_margin"]
    finite = np.isfinite(m)
    bottom.plot(a, m, "-", color=PRIMARY, linewidth=1.2)
    h3 = bottom.axhline(1.0, color=SECONDARY, linestyle="--", linewidth=1.0,
                        label="margin 1 (spring = required)")
    handles.append(h3)
    bottom.set_ylabel("spring margin (spring / required)")
    if finite.any():
        i = int(np.nanargmin(m))
        least = float(m[i])
        greatest = float(np.nanmax(m))
        # Near where the required force falls to 0 the margin grows without
        # bound: show 0 to twice the least margin (at least 2), not the spike.
        limit = min(greatest, max(2.0, 2.0 * least))
        limit = max(limit, 1.2)
        bottom.set_ylim(min(0.0, least) - 0.04 * limit, 1.05 * limit)
        h4, = bottom.plot([a[i]], [least], "o", color=SECONDARY, markersize=5,
                          label=f"least margin {least:.3g} at {a[i]:.1f} deg")
        handles.append(h4)
        note = "margin where the required force is > 0"
        if greatest > 1.05 * limit:
            note += f"; above {1.05 * limit:.3g} off scale (greatest {greatest:.3g})"
        bottom.set_title(note, loc="right", fontsize=8)
    else:
        bottom.set_ylim(0.0, 2.0)
        bottom.text(180.0, 1.5, "required force <= 0 over the whole cycle: no margin", ha="center",
                    va="center", fontsize=10, color="#707070")
    panel(bottom, [("spring margin", m)])
    _legend_below(fig, bottom, handles + bands + flights, ncol=4)


def _draw_sweep(ax, job, panel):
    ax.set_xlabel(job["x_label"])
    ax.grid(True, color="#d0d0d0", linewidth=0.6)
    ax.set_axisbelow(True)
    left = [s for s in job["series"] if s["axis"] == "left"]
    right = [s for s in job["series"] if s["axis"] == "right"]
    ax2 = _twin(ax) if right else None
    markers = ["o", "s", "^", "D", "v", "P", "X", "*"]
    colours = [PRIMARY, SECONDARY, "#1b7837", "#762a83", "#e08214", "#35978f", "#8c510a", "#4d4d4d"]
    handles = []
    for k, s in enumerate(job["series"]):
        target = ax if s["axis"] == "left" else ax2
        style = "-" if s["axis"] == "left" else "--"
        h, = target.plot(job["x"], s["y"], style, marker=markers[k % len(markers)],
                         color=colours[k % len(colours)], linewidth=1.2, markersize=5,
                         label=s["label"] + (" (right axis)" if s["axis"] == "right" and left else ""))
        handles.append(h)
    if left:
        ax.set_ylabel(job["y_label"] or "; ".join(s["label"] for s in left))
    else:
        ax.set_yticks([])
    if left:
        panel(ax, [(s["label"], s["y"]) for s in left])
    if right:
        ax2.set_ylabel(job["y_label_right"] or "; ".join(s["label"] for s in right))
        panel(ax2, [(s["label"], s["y"]) for s in right], "right")
        _legend(ax2, handles)
    else:
        _legend(ax, handles)


def write_png(fig, path, fmt="png"):
    """Save fig as PNG (or SVG) at path atomically (temporary file + os.replace)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format=fmt, dpi=DPI, metadata=PNG_METADATA if fmt == "png" else SVG_METADATA)
    _write_atomic(path, buffer.getvalue())


def make_figures(root):
    jobs = load_all(root)
    fig_dir = os.path.join(root, "figures")
    try:
        os.makedirs(fig_dir, exist_ok=True)
    except OSError as e:
        raise InputError(fig_dir, f"cannot create folder: {e}")
    written = []
    records = []
    for job in jobs:
        out = os.path.join(fig_dir, job["name"] + ".png")
        fig, record = draw(job)
        records.append(record)
        try:
            write_png(fig, out)
        except OSError as e:
            raise InputError(out, f"cannot write: {e}")
        written.append(out)
        if job["svg"]:
            out_svg = os.path.join(fig_dir, job["name"] + ".svg")
            try:
                write_png(fig, out_svg, "svg")
            except OSError as e:
                raise InputError(out_svg, f"cannot write: {e}")
            written.append(out_svg)
    drawn = os.path.join(root, "traces", "drawn.json")
    try:
        _write_atomic(drawn, (json.dumps(records, indent=1) + "\n").encode("utf-8"))
    except OSError as e:
        raise InputError(drawn, f"cannot write: {e}")
    return written


def _write_atomic(path, data):
    """Write bytes to path through a temporary file in its folder (no fsync:
    the rename alone keeps a half-written file from ever having the final
    name; fsync would cost about 0.2 s a figure)."""
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp",
                               dir=os.path.dirname(path))
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


# --------------------------------------------------------------------------
# Self-test

CSV_HEADER = ("time_s,cam_angle_deg,segment,theoretical_accel_m_per_s2,follower_accel_m_per_s2,"
              "contact_force_N,vertical_force_N,pressure_angle_deg,cam_torque_N_m,cam_speed_rad_per_s,"
              "contact_stiffness_N_per_m,lift_m,lift_error_m,theoretical_lift_m,theoretical_velocity_m_per_s,"
              "theoretical_jerk_m_per_s3,contact_stress_Pa,spring_force_N,spring_required_force_N,"
              "spring_margin").split(",")
SELF_TEST_MARK = ".make_figures-self-test"


def _synthetic_rows(n=720):
    rows = []
    omega = 1500.0 * 2.0 * math.pi / 60.0
    for i in range(n):
        # time order as coscad writes it: starts just before 360 deg, wraps
        ang = (360.0 - 0.5 * 360.0 / n + i * 360.0 / n) % 360.0
        if 30.0 <= ang < 150.0:
            seg, ph = "rise", (ang - 30.0) / 120.0
        elif 210.0 <= ang < 330.0:
            seg, ph = "return", (ang - 210.0) / 120.0
        else:
            seg, ph = "dwell", None
        sign = 1.0 if seg == "rise" else -1.0
        theo = 0.0 if ph is None else sign * 600.0 * math.sin(2.0 * math.pi * ph)
        foll = theo + 80.0 * math.sin(math.radians(ang) * 23.0) * math.exp(-((ang % 180.0) / 90.0))
        force = 500.0 - 0.4 * theo + 30.0 * math.sin(math.radians(ang) * 17.0)
        press = 0.0 if ph is None else sign * 20.0 * math.sin(math.pi * ph)
        torque = 0.0 if ph is None else sign * 12.0 * math.sin(2.0 * math.pi * ph)
        speed = omega * (1.0 + 0.002 * math.sin(math.radians(ang) * 2.0))
        lift = 0.0 if ph is None else 0.02 * (ph if seg == "rise" else 1.0 - ph)
        if 150.0 <= ang < 210.0:
            lift = 0.02
        lerr = 1.5e-5 * math.sin(math.radians(ang) * 5.0)
        beta_s = math.radians(120.0) / omega  # a stroke's duration (s)
        vel = 0.0 if ph is None else sign * 0.02 / beta_s
        jerk = 0.0 if ph is None else sign * 600.0 * 2.0 * math.pi * math.cos(2.0 * math.pi * ph) / beta_s
        stress = 900e6 * math.sqrt(force / 500.0)
        spring = 300.0 + 21000.0 * lift
        required = -0.4 * theo
        margin = f"{spring / required:.9g}" if required > 0.0 else ""
        rows.append([f"{i / (n * 25.0):.9g}", f"{ang:.9g}", seg, f"{theo:.9g}", f"{foll:.9g}",
                     f"{force:.9g}", f"{force:.9g}", f"{press:.9g}", f"{torque:.9g}", f"{speed:.9g}",
                     "1.18e8", f"{lift:.9g}", f"{lerr:.9g}", f"{lift:.9g}", f"{vel:.9g}", f"{jerk:.9g}",
                     f"{stress:.9g}", f"{spring:.9g}", f"{required:.9g}", margin])
    return rows


def _write_csv(path, header, rows):
    with open(path, "w", encoding="utf-8", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        w.writerows(rows)


def _write_json(path, obj):
    with open(path, "w", encoding="utf-8") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")


def _png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def _expect_error(root, fragment, label):
    try:
        make_figures(root)
    except InputError as e:
        if fragment not in str(e):
            return f"{label}: error message {str(e)!r} lacks {fragment!r}"
        return None
    return f"{label}: malformed input was accepted"


def _check_drawn(root, rows):
    """What traces/drawn.json says was drawn, against the synthetic trace."""
    problems = []
    with open(os.path.join(root, "traces", "drawn.json"), encoding="utf-8") as f:
        drawn = {r["name"]: r for r in json.load(f)}
    force = drawn["st_contact_force"]["panels"][0]
    lo, hi = force["y_limits"]
    if not lo < 0.0 < hi:  # the synthetic force stays above 400 N
        problems.append(f"st_contact_force: force axis {lo:g} .. {hi:g} N leaves out 0")
    col = {c: i for i, c in enumerate(CSV_HEADER)}
    margins = [float(r[col["spring_margin"]]) for r in rows if r[col["spring_margin"]]]
    got = drawn["st_spring_margin"]["panels"][1]["series"][0]["range"]
    if got is None or got[0] != min(margins) or got[1] != max(margins):
        problems.append(f"st_spring_margin: margin drawn over {got}, the trace's finite margins span "
                        f"{min(margins)} .. {max(margins)}")
    svaj = drawn["st_svaj"]
    if svaj["breaks"] != [90.0, 270.0] or len(svaj["panels"]) != 4 or len(svaj["segments"]) != 6:
        problems.append(f"st_svaj: breaks {svaj['breaks']}, {len(svaj['panels'])} panels, "
                        f"{len(svaj['segments'])} segments; expected [90, 270], 4, 6")
    lift = svaj["panels"][0]["series"][0]["range"]
    if lift != [0.0, 20.0]:  # the synthetic lift is 0 .. 0.02 m, drawn in mm
        problems.append(f"st_svaj: lift drawn over {lift} mm, expected [0, 20]")
    if drawn["st_acceleration"]["segments"] != [[0.0, 30.0, "dwell"], [30.0, 150.0, "rise"],
                                                [150.0, 210.0, "dwell"], [210.0, 330.0, "return"],
                                                [330.0, 360.0, "dwell"]]:
        problems.append(f"st_acceleration: segments from the trace {drawn['st_acceleration']['segments']}")
    return problems


def self_test(root):
    traces = os.path.join(root, "traces")
    mark = os.path.join(traces, SELF_TEST_MARK)
    if os.path.exists(os.path.join(traces, "index.json")) and not os.path.exists(mark):
        raise InputError(os.path.join(traces, "index.json"),
                         "exists and was not made by --self-test; use an empty folder")
    os.makedirs(traces, exist_ok=True)
    open(mark, "w").close()
    _write_csv(os.path.join(traces, "cycle.csv"), CSV_HEADER, _synthetic_rows())
    speeds = [500, 1000, 1500, 2000, 2500, 3000]
    index = [
        {"name": "st_acceleration", "title": "Self-test: follower acceleration", "kind": "acceleration",
         "csv": "traces/cycle.csv", "cycle": 3},
        {"name": "st_contact_force", "title": "Self-test: contact force and pressure angle",
         "kind": "contact_force", "csv": "traces/cycle.csv", "cycle": 3},
        {"name": "st_torque_speed", "title": "Self-test: cam torque and cam speed",
         "kind": "torque_speed", "csv": "traces/cycle.csv", "cycle": 3},
        {"name": "st_lift_error", "title": "Self-test: lift error", "kind": "lift_error",
         "csv": "traces/cycle.csv"},
        {"name": "st_svaj", "title": "Self-test: lift, velocity, acceleration and jerk", "kind": "svaj",
         "csv": "traces/cycle.csv", "breaks": [90.0, 270.0],
         "segments": [{"start_deg": 0.0, "end_deg": 30.0, "kind": "dwell", "label": "dwell"},
                      {"start_deg": 30.0, "end_deg": 150.0, "kind": "rise", "label": "rise (cycloidal)"},
                      {"start_deg": 150.0, "end_deg": 210.0, "kind": "dwell", "label": "dwell"},
                      {"start_deg": 210.0, "end_deg": 270.0, "kind": "return", "label": "return (table)"},
                      {"start_deg": 270.0, "end_deg": 330.0, "kind": "return", "label": "return (table)"},
                      {"start_deg": 330.0, "end_deg": 360.0, "kind": "dwell", "label": "dwell"}]},
        {"name": "st_spring_margin", "title": "Self-test: spring force and margin", "kind": "spring_margin",
         "csv": "traces/cycle.csv", "cycle": 3, "flights": [[100.0, 110.0]]},
        {"name": "st_contact_stress", "title": "Self-test: contact stress " + "and a long title " * 6,
         "kind": "contact_stress", "csv": "traces/cycle.csv", "cycle": 3},
        {"name": "st_small_torque_speed", "title": "Self-test: small cam torque and speed",
         "kind": "torque_speed", "csv": "traces/cycle.csv", "cycle": 3, "size": "small"},
        {"name": "st_sweep", "title": "Self-test: peaks against cam speed", "kind": "sweep",
         "x_label": "cam speed (rpm)", "x": speeds,
         "series": [
             {"label": "peak contact force (N)", "axis": "left",
              "y": [500 + 0.1 * s + 40 * math.sin(s / 400.0) for s in speeds]},
             {"label": "min contact force (N)", "axis": "left",
              "y": [300 - 0.05 * s for s in speeds]},
             {"label": "peak deviation (m/s\u00b2)", "axis": "right",
              "y": [1e-4 * s * s for s in speeds]}]},
    ]
    index_path = os.path.join(traces, "index.json")
    _write_json(index_path, index)

    problems = []
    first = make_figures(root)
    digests = {}
    for p in first:
        size = os.path.getsize(p) if os.path.exists(p) else 0
        if size == 0:
            problems.append(f"{p}: missing or empty")
            continue
        dims = _png_size(p)
        if dims is None:
            problems.append(f"{p}: not a PNG")
        elif dims != {"small": (600, 330), "svaj": (900, 900), "margin": (900, 700)}.get(
                next((k for k in ("small", "svaj", "margin") if k in os.path.basename(p)), ""), (900, 500)):
            problems.append(f"{p}: {dims[0]}x{dims[1]} px, expected 900x500 (600x330 small, 900x900 svaj, "
                            f"900x700 spring margin)")
        with open(p, "rb") as f:
            digests[p] = f.read()
    if len(first) != len(index):
        problems.append(f"{len(first)} figures written, expected {len(index)}")
    for p in make_figures(root):
        with open(p, "rb") as f:
            if f.read() != digests.get(p):
                problems.append(f"{p}: differs between two runs (not deterministic)")
    problems += _check_drawn(root, _synthetic_rows())
    leftovers = [n for n in os.listdir(os.path.join(root, "figures")) if n.endswith(".tmp")]
    if leftovers:
        problems.append(f"temporary files left in figures/: {', '.join(leftovers)}")

    # Malformed inputs must be rejected with a message naming the problem.
    bad_csv = os.path.join(traces, "bad.csv")
    one = [{"name": "st_bad", "title": "bad", "kind": "contact_force", "csv": "traces/bad.csv"}]
    rows = _synthetic_rows(20)
    cases = [
        ("missing column", [c for c in CSV_HEADER if c != "pressure_angle_deg"],
         [r[:7] + r[8:] for r in rows], "pressure_angle_deg"),
        ("non-numeric value", CSV_HEADER, rows[:5] + [rows[5][:5] + ["abc"] + rows[5][6:]] + rows[6:],
         "line 7: column contact_force_N"),
        ("short row", CSV_HEADER, rows[:3] + [rows[3][:4]], "line 5"),
    ]
    _write_json(index_path, one)
    for label, header, body, fragment in cases:
        _write_csv(bad_csv, header, body)
        msg = _expect_error(root, fragment, label)
        if msg:
            problems.append(msg)
    _write_json(index_path, [dict(one[0], csv="traces/cycle.csv", size="tiny")])
    msg = _expect_error(root, "\"size\" must be one of", "unknown size")
    if msg:
        problems.append(msg)
    for bad, fragment in (({"breaks": [400.0]}, "\"breaks\" must be a list of cam angles"),
                          ({"segments": [{"start_deg": 30.0, "end_deg": 20.0, "kind": "rise", "label": "rise"}]},
                           "segments[0]: expected start_deg < end_deg")):
        _write_json(index_path, [dict(one[0], csv="traces/cycle.csv", **bad)])
        msg = _expect_error(root, fragment, f"bad {next(iter(bad))}")
        if msg:
            problems.append(msg)
    _write_json(index_path, one)
    os.unlink(bad_csv)
    msg = _expect_error(root, "bad.csv: file not found", "missing CSV")
    if msg:
        problems.append(msg)
    with open(index_path, "w") as f:
        f.write("[{\"name\": ")
    msg = _expect_error(root, "malformed JSON", "malformed index.json")
    if msg:
        problems.append(msg)
    os.unlink(index_path)
    msg = _expect_error(root, "index.json: file not found", "missing index.json")
    if msg:
        problems.append(msg)
    if os.path.exists(os.path.join(root, "figures", "st_bad.png")):
        problems.append("a figure was written for malformed input")
    _write_json(index_path, index)  # leave the good index for reuse of DIR

    for p in problems:
        sys.stderr.write(f"{PROG}: self-test: {p}\n")
    if problems:
        return 1
    print(f"{PROG}: self-test passed: {len(first)} figures in {os.path.join(root, 'figures')}")
    return 0


# --------------------------------------------------------------------------


def main(argv):
    args = argv[1:]
    if len(args) == 2 and args[0] == "--self-test":
        mode, root = "self-test", args[1]
    elif len(args) == 1 and not args[0].startswith("-"):
        mode, root = "draw", args[0]
    else:
        sys.stderr.write(f"usage: {PROG}.py DIR | {PROG}.py --self-test DIR\n")
        return 2
    try:
        if mode == "self-test":
            return self_test(root)
        if not os.path.isdir(root):
            raise InputError(root, "report folder not found")
        written = make_figures(root)
        print(f"{PROG}: {len(written)} figures written to {os.path.join(root, 'figures')}")
        return 0
    except InputError as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
