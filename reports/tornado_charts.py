#!/usr/bin/python3
"""Tornado charts of a sensitivity study (coscad sensitivity --plot DIR).

Usage: tornado_charts.py DIR

Reads DIR/sensitivity.json (the JSON of `coscad sensitivity`: local
elasticities, or with "method": "morris" the Morris mu* and sigma) and
writes, per criterion, DIR/figures/NAME.png and DIR/figures/NAME.svg (NAME
the criterion with dots as underscores) and DIR/figures/index.json, the list
drawn. A local chart has one bar per key, the elasticity (per cent of the
criterion per per cent of the key), sorted by its size, the largest on top,
with the error estimate as a whisker; a Morris chart has mu* as the bar
and sigma as a marker. At most 15 keys per chart. Needs python3-matplotlib.
"""
import json
import os
import sys

# The python3 first on PATH may not be Debian's (e.g. a pyenv shim) and then
# has no Debian python3-matplotlib: run again under /usr/bin/python3, as
# make_figures.py does.
try:
    import matplotlib
except ImportError:
    _debian = "/usr/bin/python3"
    if (os.environ.get("COSCAD_TORNADO_CHARTS_REEXEC") != "1"
            and os.path.realpath(sys.executable) != os.path.realpath(_debian)
            and os.access(_debian, os.X_OK)):
        os.environ["COSCAD_TORNADO_CHARTS_REEXEC"] = "1"
        os.execv(_debian, [_debian, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write("tornado_charts: error: python module matplotlib not found for "
                     f"{sys.executable} (install Debian package python3-matplotlib)\n")
    sys.exit(1)

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_KEYS = 15


def file_name(criterion):
    return criterion.replace(".", "_")


def draw_local(name, entry, out):
    rows = entry["keys"][:MAX_KEYS][::-1]  # largest on top
    keys = [r["key"] for r in rows]
    e = [r["elasticity"] for r in rows]
    # error of the elasticity: x / f times the derivative's error
    err = [abs(r["key_value"] / entry["value"]) * r["error"] if entry["value"] else 0.0 for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 0.35 * len(rows) + 1.6), dpi=100)
    colours = ["#c0392b" if v < 0 else "#2471a3" for v in e]
    ax.barh(range(len(rows)), e, xerr=err, color=colours, ecolor="black", capsize=2)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(keys, fontsize=8)
    ax.axvline(0.0, color="black", linewidth=0.8)
    ax.set_xlabel("elasticity (% change of the criterion per % of the key)")
    ax.set_title(f"{name} = {entry['value']:.6g}", fontsize=10)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{file_name(name)}.{ext}"), metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)


def draw_morris(name, entry, out):
    rows = entry["keys"][:MAX_KEYS][::-1]
    keys = [r["key"] for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 0.35 * len(rows) + 1.6), dpi=100)
    ax.barh(range(len(rows)), [r["mu_star"] for r in rows], color="#2471a3", label="mu*")
    ax.plot([r["sigma"] for r in rows], range(len(rows)), "kD", markersize=4, label="sigma")
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels(keys, fontsize=8)
    ax.set_xlabel("elementary effect over the key's range (criterion's unit)")
    ax.set_title(f"{name}: Morris screening", fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{file_name(name)}.{ext}"), metadata={"Date": None} if ext == "svg" else None)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print("usage: tornado_charts.py DIR", file=sys.stderr)
        return 2
    root = sys.argv[1]
    with open(os.path.join(root, "sensitivity.json"), encoding="utf-8") as f:
        study = json.load(f)
    out = os.path.join(root, "figures")
    os.makedirs(out, exist_ok=True)
    plt.rcParams["svg.hashsalt"] = "coscad"
    drawn = []
    morris = study.get("method") == "morris"
    for name, entry in study["criteria"].items():
        if not entry["keys"]:
            continue
        (draw_morris if morris else draw_local)(name, entry, out)
        drawn.append({"criterion": name, "png": f"figures/{file_name(name)}.png", "svg": f"figures/{file_name(name)}.svg"})
    with open(os.path.join(out, "index.json"), "w", encoding="utf-8") as f:
        json.dump(drawn, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
