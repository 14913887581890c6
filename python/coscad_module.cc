// coscad._coscad: the engine for Python (pybind11). The functions take a
// case as coscad's own inputs (a TOML path, an object shaped like the JSON
// `case` echo, --set assignments) and return the JSON the CLI writes,
// converted to Python objects, so names and numbers are the CLI's; traces
// and per-realisation criteria come as NumPy arrays. Every call releases the
// GIL: from resolving the case (after the Python inputs are read) to the
// finished JSON and trace, which are converted once it is taken back.
// InputError and SolverFailure become coscad.InputError (a ValueError)
// and coscad.SolverError (a RuntimeError) with the CLI's messages; the
// package's __init__.py wraps these functions in the documented API.
#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/api.h"
#include "engine/json_results.h"
#include "engine/jump_speed.h"
#include "engine/montecarlo.h"
#include "engine/process_memory.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/sweep.h"
#include "engine/trace_csv.h"
#include "reference/input_error.h"
#include "validation/summary.h"
#include "validation/table_suite.h"

namespace py = pybind11;
using nlohmann::json;

namespace {

py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const json& e : j) l.append(to_python(e));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(*it);
      return d;
    }
    default: throw std::runtime_error("coscad: a JSON value of unexpected type");
  }
}

json from_python(const py::handle& o, const std::string& at) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) return o.cast<double>();
  if (py::isinstance<py::float_>(o)) return o.cast<double>();
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    json j = json::object();
    for (auto item : o.cast<py::dict>()) {
      const std::string key = py::str(item.first);
      j[key] = from_python(item.second, at.empty() ? key : at + "." + key);
    }
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    json j = json::array();
    for (auto e : o) j.push_back(from_python(e, at));
    return j;
  }
  // NumPy scalars and other numbers
  if (py::hasattr(o, "__float__") && !py::isinstance<py::str>(o)) return o.cast<double>();
  coscad::throw_input_error("case: " + at, "a number, boolean, text, list or table",
                            "a Python " + std::string(py::str(o.get_type().attr("__name__"))));
}

// The vector's buffer itself becomes the array's (no copy); the array owns it.
py::array_t<double> to_array(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free_when_done);
}

// The text column as NumPy's fixed-width str (what numpy.array makes of a
// list of str), filled from the codes into its few kind names.
py::array text_array(const std::vector<std::string>& kinds, const std::vector<std::uint8_t>& codes) {
  std::size_t width = 1;
  for (const std::string& k : kinds) width = std::max(width, k.size());
  std::vector<char32_t> wide(kinds.size() * width, U'\0');  // UCS-4, zero padded
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    for (std::size_t c = 0; c < kinds[i].size(); ++c) wide[i * width + c] = static_cast<unsigned char>(kinds[i][c]);
  }
  py::array out(py::dtype("<U" + std::to_string(width)), std::vector<py::ssize_t>{static_cast<py::ssize_t>(codes.size())});
  auto* to = static_cast<char32_t*>(out.mutable_data());
  for (std::size_t k = 0; k < codes.size(); ++k) {
    std::copy_n(wide.data() + codes[k] * width, width, to + k * width);
  }
  return out;
}

// The case object as JSON, read with the GIL held; each call resolves the
// case from it (case_from_inputs: the TOML file, the key registry's checks)
// in its one stretch without the GIL, so a busy Python thread delays it only
// when the GIL is taken back at the end.
json case_object(const py::object& object) { return object.is_none() ? json() : from_python(object, ""); }

void warn(const std::string& text) {
  if (text.empty()) return;
  if (PyErr_WarnEx(PyExc_RuntimeWarning, ("coscad: warning: " + text).c_str(), 2) != 0) throw py::error_already_set();
}

// Where the last simulate call of this thread spent its time, in ms
// (bench/python_module.py reads it with _coscad.last_simulate_profile()).
// `case` is the case read and resolved (engine/setup.h: files, fits, the
// cam check, the model); `run` is simulate's own timed region, the one
// `coscad simulate --repeat` reports; `simulate` is the whole simulate call.
struct SimulateProfile {
  double case_ms = 0, stability_ms = 0, simulate_ms = 0, run_ms = 0, json_ms = 0, trace_ms = 0, arrays_ms = 0,
         document_ms = 0, total_ms = 0;
};
thread_local SimulateProfile last_profile;

class Stopwatch {
 public:
  // Milliseconds since the last lap (or the start).
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

py::tuple simulate(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  SimulateProfile p;
  Stopwatch watch;
  const json given = case_object(object);
  std::optional<coscad::Setup> setup;
  std::string warning;
  {
    py::gil_scoped_release release;
    setup = coscad::resolve(coscad::case_from_inputs(path, given, sets));
    p.case_ms = watch.lap();
    warning = coscad::rk4_stability_warning(*setup);
    p.stability_ms = watch.lap();
  }
  warn(warning);  // before the run, as the CLI prints it (the GIL is needed for it)
  const double warn_ms = watch.lap();
  coscad::SimulationResult r;
  coscad::TraceColumns t;
  json j;
  {
    py::gil_scoped_release release;
    r = coscad::simulate(*setup);
    p.simulate_ms = watch.lap();
    p.run_ms = r.wall_time_s * 1e3;
    j = coscad::simulation_to_json(r, true);
    p.json_ms = watch.lap();
    t = coscad::trace_columns(r);
    p.trace_ms = watch.lap();
  }
  // The trace's block goes to NumPy as it is: each numeric column an array
  // over its own part of it (no copy), the block freed with the last of them.
  const double* block = t.values.get();
  py::capsule owner(t.values.release(), [](void* v) { delete[] static_cast<double*>(v); });
  py::dict trace;
  const auto rows = static_cast<py::ssize_t>(t.rows);
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    if (k == coscad::TraceColumns::segment_column) {
      trace[py::str(t.names[k])] = text_array(t.segment_kinds, t.segment_codes);
    } else {
      trace[py::str(t.names[k])] = py::array_t<double>(rows, block + k * t.rows, owner);
    }
  }
  p.arrays_ms = watch.lap();
  py::object document = to_python(j);
  p.document_ms = watch.lap() + warn_ms;
  p.total_ms = p.case_ms + p.stability_ms + p.simulate_ms + p.json_ms + p.trace_ms + p.arrays_ms + p.document_ms;
  last_profile = p;
  return py::make_tuple(std::move(document), std::move(trace));
}

py::object theory(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  const json given = case_object(object);
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::theory_to_json(coscad::theory_case(coscad::case_from_inputs(path, given, sets)));
  }
  return to_python(j);
}

py::tuple montecarlo(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                     std::size_t samples, std::uint64_t seed, unsigned threads) {
  const json given = case_object(object);
  json j;
  std::vector<std::pair<std::string, std::vector<double>>> columns;
  {
    py::gil_scoped_release release;
    const coscad::Case c = coscad::case_from_inputs(path, given, sets);
    const coscad::MonteCarloOptions o{samples, seed, threads, {}};
    const std::vector<coscad::CriteriaSample> s = coscad::montecarlo_samples(c, o);
    j = coscad::montecarlo_to_json(c, o, s);
    if (!s.empty()) {
      for (const auto& [name, value] : s.front()) {
        (void)value;
        columns.emplace_back(name, coscad::criterion_values(s, name));
      }
    }
  }
  py::dict per;
  for (auto& [name, values] : columns) per[py::str(name)] = to_array(std::move(values));
  return py::make_tuple(to_python(j), per);
}

py::object sweep(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                 const std::string& key, const std::vector<std::string>& values, std::size_t samples,
                 std::uint64_t seed, unsigned threads) {
  const json given = case_object(object);
  coscad::SweepOptions o;
  o.key = key;
  o.values = values;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::run_sweep(coscad::case_from_inputs(path, given, sets), o);
  }
  return to_python(j);
}

py::object jump_speed(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                      double resolution_rpm) {
  const json given = case_object(object);
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::jump_onset_to_json(coscad::find_jump_onset(coscad::case_from_inputs(path, given, sets), resolution_rpm));
  }
  return to_python(j);
}

py::object validate(const std::vector<std::string>& suites, const std::string& data) {
  json j;
  {
    py::gil_scoped_release release;
    const std::string dir = data.empty() ? coscad::default_data_dir() : data;
    j = coscad::validation_summary_json(coscad::run_table_suites(dir, suites, {}));
  }
  return to_python(j);
}

}  // namespace

PYBIND11_MODULE(_coscad, m) {
  m.doc() = "coscad engine (use the coscad package)";
  static py::exception<coscad::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<coscad::SolverFailure> solver_error(m, "SolverError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const coscad::InputError& e) {
      input_error(e.what());
    } catch (const coscad::SolverFailure& e) {
      solver_error(e.what());
    }
  });
  m.attr("__version__") = coscad::version();
  // The CLI's memory policy (engine/process_memory.h): freed buffers stay
  // with the process, so a second run (and NumPy's result arrays) takes no
  // first-touch page faults. Process-wide, as in the CLI; results do not
  // depend on it.
  coscad::keep_freed_memory();
  m.def("simulate", &simulate);
  m.def("last_simulate_profile", [] {
    const SimulateProfile& p = last_profile;
    py::dict d;
    d["case_ms"] = p.case_ms;
    d["stability_ms"] = p.stability_ms;
    d["simulate_ms"] = p.simulate_ms;
    d["run_ms"] = p.run_ms;
    d["json_ms"] = p.json_ms;
    d["trace_ms"] = p.trace_ms;
    d["arrays_ms"] = p.arrays_ms;
    d["document_ms"] = p.document_ms;
    d["total_ms"] = p.total_ms;
    return d;
  });
  m.def("theory", &theory);
  m.def("montecarlo", &montecarlo);
  m.def("sweep", &sweep);
  m.def("jump_speed", &jump_speed);
  m.def("validate", &validate);
  m.def("keys", [] { return to_python(coscad::case_keys_json()); });
  m.def("data_dir", [] { return coscad::data_dir(); });
}
