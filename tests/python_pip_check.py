"""The pip-installed module against this build's CLI (tests/python_pip_install.cmake).

python_pip_check.py CLI_JSON VENV SOURCE, run by VENV's interpreter from a
folder with nothing of coscad's in it: `import coscad` comes from VENV,
holds every file of SOURCE/python/coscad/ but the build's own, reads its
data from the package's coscad/data, passes the analytic validation suite
there, and gives the basic case's criteria equal, value by value and to the
bit, to CLI_JSON (`coscad simulate --no-timing --json` of the same build).
"""
import json
import numbers
import os
import sys

import coscad

cli_json, venv, source = sys.argv[1:]
venv = os.path.realpath(venv)
package = os.path.dirname(os.path.realpath(coscad.__file__))
if not package.startswith(venv + os.sep):
    sys.exit(f"import coscad took {package}, not the package installed in {venv}")

# Every file of python/coscad/ but the build's own is in the installed package.
build_files = {"CMakeLists.txt", "__pycache__"}
for name in sorted(os.listdir(os.path.join(source, "python", "coscad"))):
    if name not in build_files and not os.path.exists(os.path.join(package, name)):
        sys.exit(f"the installed package {package} lacks {name} of python/coscad")

data = os.path.realpath(coscad.data_dir())
if data != os.path.join(package, "data"):
    sys.exit(f"coscad.data_dir() is {data}, expected the package's own {os.path.join(package, 'data')}")
for f in ("validation", "thesis/table_6_2.csv", "report/figures.toml", "reports/make_figures.py"):
    if not os.path.exists(os.path.join(data, f)):
        sys.exit(f"the installed data {data} lacks {f}")
v = coscad.validate(suites=["analytic"])
if v["failed"] != 0 or v["passed"] == 0:
    sys.exit(f"validate(analytic) from the installed data: {v['passed']} passed, {v['failed']} failed")



def same(path, want, got):
    """The numbers compared, after checking got equals want value by value:
    the same names, numbers to the bit, None where the CLI wrote null."""
    if isinstance(want, dict):
        if not isinstance(got, dict) or set(want) != set(got):
            sys.exit(f"{path}: the CLI has {sorted(want)}, the module {sorted(got) if isinstance(got, dict) else got!r}")
        return sum(same(f"{path}.{k}", want[k], got[k]) for k in want)
    if isinstance(want, list):
        if not isinstance(got, (list, tuple)) or len(want) != len(got):
            sys.exit(f"{path}: the CLI has {want!r}, the module {got!r}")
        return sum(same(f"{path}[{i}]", w, g) for i, (w, g) in enumerate(zip(want, got)))
    if isinstance(want, numbers.Number) and not isinstance(want, bool):
        if not isinstance(got, numbers.Number) or isinstance(got, bool) or got != want:
            sys.exit(f"{path}: the CLI wrote {want!r}, the module gives {got!r}")
        return 1
    if want != got or type(want) is not type(got):
        sys.exit(f"{path}: the CLI wrote {want!r}, the module gives {got!r}")
    return 0


cli = json.load(open(cli_json))["criteria"]
compared = same("criteria", cli, coscad.simulate().criteria)
# Not an empty or foreign object: the criteria the thesis tabulates are there.
for group in ("contact_force_N", "cam_torque_N_m", "peak_deviation_m_per_s2", "rms_deviation_m_per_s2", "jump"):
    if group not in cli:
        sys.exit(f"the CLI's criteria lack {group}: not simulate's criteria")
print(f"coscad {coscad.__version__} from {package}: data {data}, validate analytic {v['passed']} passed, "
      f"{compared} criteria equal to the CLI's")
