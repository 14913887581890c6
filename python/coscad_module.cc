// coscad._coscad: the engine for Python (pybind11). The functions take a
// case as coscad's own inputs (a TOML path, an object shaped like the JSON
// `case` echo, --set assignments) and return the JSON the CLI writes,
// converted to Python objects, so names and numbers are the CLI's; traces
// and per-realisation criteria come as NumPy arrays. Every run releases the
// GIL. InputError and SolverFailure become coscad.InputError (a ValueError)
// and coscad.SolverError (a RuntimeError) with the CLI's messages; the
// package's __init__.py wraps these functions in the documented API.
#include <string>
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

coscad::Case make_case(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  const json j = object.is_none() ? json() : from_python(object, "");
  return coscad::case_from_inputs(path, j, sets);
}

void warn(const std::string& text) {
  if (text.empty()) return;
  if (PyErr_WarnEx(PyExc_RuntimeWarning, ("coscad: warning: " + text).c_str(), 2) != 0) throw py::error_already_set();
}

py::tuple simulate(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  const coscad::Case c = make_case(path, object, sets);
  warn(coscad::rk4_stability_warning(c));
  coscad::SimulationResult r;
  coscad::TraceColumns t;
  json j;
  {
    py::gil_scoped_release release;
    r = coscad::simulate_case(c);
    j = coscad::simulation_to_json(r, true);
    t = coscad::trace_columns(r);
  }
  // The text column as codes into its few distinct names (__init__.py makes
  // the array of str with one NumPy take: a tenth of the time of 3600 str).
  std::vector<std::string> kinds;
  py::array_t<std::uint8_t> codes(static_cast<py::ssize_t>(t.segment.size()));
  std::uint8_t* code = codes.mutable_data();
  for (std::size_t k = 0; k < t.segment.size(); ++k) {
    std::size_t i = 0;
    while (i < kinds.size() && kinds[i] != t.segment[k]) ++i;
    if (i == kinds.size()) kinds.push_back(t.segment[k]);
    code[k] = static_cast<std::uint8_t>(i);
  }
  py::dict trace;
  for (std::size_t k = 0; k < t.names.size(); ++k) {
    if (k == coscad::TraceColumns::segment_column) trace[py::str(t.names[k])] = py::make_tuple(py::cast(kinds), codes);
    else trace[py::str(t.names[k])] = to_array(std::move(t.values[k]));
  }
  return py::make_tuple(to_python(j), trace);
}

py::object theory(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  const coscad::Case c = make_case(path, object, sets);
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::theory_to_json(coscad::theory_case(c));
  }
  return to_python(j);
}

py::tuple montecarlo(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                     std::size_t samples, std::uint64_t seed, unsigned threads) {
  const coscad::Case c = make_case(path, object, sets);
  const coscad::MonteCarloOptions o{samples, seed, threads, {}};
  json j;
  std::vector<coscad::CriteriaSample> s;
  {
    py::gil_scoped_release release;
    s = coscad::montecarlo_samples(c, o);
    j = coscad::montecarlo_to_json(c, o, s);
  }
  py::dict per;
  if (!s.empty()) {
    for (const auto& [name, value] : s.front()) {
      (void)value;
      per[py::str(name)] = to_array(coscad::criterion_values(s, name));
    }
  }
  return py::make_tuple(to_python(j), per);
}

py::object sweep(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                 const std::string& key, const std::vector<std::string>& values, std::size_t samples,
                 std::uint64_t seed, unsigned threads) {
  const coscad::Case c = make_case(path, object, sets);
  coscad::SweepOptions o;
  o.key = key;
  o.values = values;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::run_sweep(c, o);
  }
  return to_python(j);
}

py::object jump_speed(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                      double resolution_rpm) {
  const coscad::Case c = make_case(path, object, sets);
  json j;
  {
    py::gil_scoped_release release;
    j = coscad::jump_onset_to_json(coscad::find_jump_onset(c, resolution_rpm));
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
  m.def("theory", &theory);
  m.def("montecarlo", &montecarlo);
  m.def("sweep", &sweep);
  m.def("jump_speed", &jump_speed);
  m.def("validate", &validate);
  m.def("keys", [] { return to_python(coscad::case_keys_json()); });
  m.def("data_dir", [] { return coscad::data_dir(); });
}
