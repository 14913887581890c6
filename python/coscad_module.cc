// coscad._coscad: the engine for Python (pybind11). The functions take a
// case as coscad's own inputs (a TOML path, an object shaped like the JSON
// `case` echo, --set assignments) and return the JSON the CLI writes,
// converted to Python objects, so names and numbers are the CLI's; traces
// and per-realisation criteria come as NumPy arrays. Every call releases the
// GIL: from resolving the case (after the Python inputs are read) to the
// finished JSON and trace, which are converted once it is taken back.
// The engine's work runs on an engine thread of the calling thread's own,
// kept between calls (EngineThread), while the calling thread waits
// (Runner): every 20 ms, or when progress is made, it takes the GIL
// back to run Python's signal handlers (Ctrl-C) and the progress callback;
// an exception from either cancels the run (engine/cancel.h) and is raised
// once the engine's threads have stopped.
// InputError and SolverFailure become coscad.InputError (a ValueError,
// with key, expected, got) and coscad.SolverError (a RuntimeError, with
// time_s, cam_angle_deg, state) with the CLI's messages; the package's
// __init__.py wraps these functions in the documented API.
#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <functional>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/api.h"
#include "engine/cancel.h"
#include "engine/case_keys.h"
#include "engine/json_results.h"
#include "engine/jump_speed.h"
#include "engine/lift_error_csv.h"
#include "engine/montecarlo.h"
#include "engine/output_file.h"
#include "engine/process_memory.h"
#include "engine/resources.h"
#include "engine/run.h"
#include "engine/sensitivity.h"
#include "engine/sweep.h"
#include "engine/trace_csv.h"
#include "reference/cam_geometry.h"
#include "reference/input_error.h"
#include "reports/benchmark_tables.h"
#include "reports/profile_writer.h"
#include "reports/report.h"
#include "reports/run_plots.h"
#include "validation/benchmark_compare.h"
#include "validation/check.h"
#include "validation/studies.h"
#include "validation/summary.h"
#include "validation/table_spec.h"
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
  // NumPy: a bool_ (which has __float__) as a boolean, an array as a list.
  if (py::hasattr(o, "dtype") && py::hasattr(o, "tolist")) {
    if (py::hasattr(o, "ndim") && o.attr("ndim").cast<int>() > 0) return from_python(o.attr("tolist")(), at);
    if (py::str(o.attr("dtype").attr("kind")).cast<std::string>() == "b") return o.attr("item")().cast<bool>();
  }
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

// The engine thread of a calling thread, started at its first call and
// kept: a thread started per call cost about 0.1 ms (the start, and a malloc
// arena that is cold again every time) on the 3 ms basic case. Each Python
// thread has its own, so calls from several Python threads still run side
// by side. The thread waits for a task, runs it and waits again; it is
// stopped and joined when its calling thread ends (at exit for the main
// thread).
class EngineThread {
 public:
  ~EngineThread() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    if (thread_ && pid_ == ::getpid()) thread_->join();
    else static_cast<void>(thread_.release());  // none, or the parent's before a fork()
  }

  // Runs task on the engine thread; returns at once. One task at a time:
  // the caller waits for the task's own completion signal before the next.
  void post(std::function<void()> task) {
    // In a child of fork() the engine thread was not copied: start another
    // (the parent's handle is left alone, it names no thread here).
    if (thread_ && pid_ != ::getpid()) static_cast<void>(thread_.release());
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      task_ = std::move(task);
      pending_ = true;
    }
    if (!thread_) {
      pid_ = ::getpid();
      thread_ = std::make_unique<std::thread>([this] { loop(); });
    }
    wake_.notify_one();
  }

  static EngineThread& of_this_thread() {
    thread_local EngineThread engine;
    return engine;
  }

 private:
  void loop() {
    for (;;) {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return pending_ || stop_; });
        if (!pending_) return;
        task = std::move(task_);
        pending_ = false;
      }
      task();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::function<void()> task_;
  bool pending_ = false, stop_ = false;
  std::unique_ptr<std::thread> thread_;
  pid_t pid_ = 0;  // the process that started thread_
};

// Runs engine work on the calling thread's engine thread while the calling
// thread waits without the GIL; see the header comment. progress(done,
// total) may be called from any engine thread: the latest pair is handed to
// the Python callback on the calling thread (with the GIL held), so a
// callback sees done increase but not necessarily every value, and always
// the last. What the engine thread touches after the work has ended (the
// completion signal) is shared, so the Runner may go as soon as it is seen.
class Runner {
 public:
  explicit Runner(py::object callback = py::none()) : callback_(std::move(callback)) {}

  // A warning for the calling thread to raise (a RuntimeWarning), from any
  // engine thread.
  void post_warning(std::string text) {
    {
      const std::lock_guard<std::mutex> lock(s_->mutex);
      s_->warnings.push_back(std::move(text));
      s_->changed = true;
    }
    s_->wake.notify_one();
  }

  void progress(std::size_t done, std::size_t total) {
    {
      const std::lock_guard<std::mutex> lock(s_->mutex);
      // Worker threads may report out of order (parallel_for counts, then
      // takes its lock): the callback sees done only grow.
      if (done < s_->done && total == s_->total) return;
      s_->done = done, s_->total = total, s_->changed = true;
    }
    s_->wake.notify_one();
  }

  std::function<void(std::size_t, std::size_t)> progress_hook() {
    if (callback_.is_none()) return {};
    return [this](std::size_t done, std::size_t total) { progress(done, total); };
  }

  // Called with the GIL held; returns with it held.
  template <class Work>
  void run(Work&& work) {
    std::atomic<bool> cancel{false};
    std::exception_ptr error;
    EngineThread::of_this_thread().post([&work, &cancel, &error, shared = s_] {
      {
        const coscad::CancelScope scope(&cancel);
        try {
          work();
        } catch (...) {
          error = std::current_exception();
        }
      }
      // The last use of the caller's state: once finished is seen, run()
      // returns and the Runner, work and error may be gone.
      const std::lock_guard<std::mutex> lock(shared->mutex);
      shared->finished = true;
      shared->wake.notify_one();
    });
    const auto wait_finished = [&] {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(s_->mutex);
      s_->wake.wait(lock, [&] { return s_->finished; });
    };
    std::optional<py::error_already_set> raised;
    try {
      for (;;) {
        bool done_now = false, changed = false;
        std::size_t done = 0, total = 0;
        std::vector<std::string> warnings;
        {
          py::gil_scoped_release release;
          std::unique_lock<std::mutex> lock(s_->mutex);
          s_->wake.wait_for(lock, kPoll, [&] { return s_->finished || s_->changed; });
          done_now = s_->finished, changed = s_->changed, done = s_->done, total = s_->total;
          s_->changed = false;
          warnings.swap(s_->warnings);
        }
        if (!raised) {
          try {
            for (const std::string& w : warnings) warn(w);
            if (PyErr_CheckSignals() != 0) throw py::error_already_set();
            if (changed && total > 0 && !callback_.is_none()) callback_(done, total);
          } catch (py::error_already_set& e) {
            raised.emplace(std::move(e));
            cancel = true;  // the engine stops at its next check
          }
        }
        if (done_now) break;
      }
    } catch (...) {
      cancel = true;
      wait_finished();
      throw;
    }
    if (raised) throw std::move(*raised);
    if (error) std::rethrow_exception(error);
  }

 private:
  static constexpr std::chrono::milliseconds kPoll{20};
  struct Shared {
    std::mutex mutex;
    std::condition_variable wake;
    std::size_t done = 0, total = 0;
    bool changed = false, finished = false;
    std::vector<std::string> warnings;
  };
  py::object callback_;
  std::shared_ptr<Shared> s_ = std::make_shared<Shared>();
};

py::tuple simulate(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  SimulateProfile p;
  Stopwatch watch;
  const json given = case_object(object);
  std::optional<coscad::Setup> setup;
  std::string warning;
  Runner runner;
  coscad::SimulationResult r;
  coscad::TraceColumns t;
  json j;
  runner.run([&] {
    setup = coscad::resolve(coscad::case_from_inputs(path, given, sets));
    p.case_ms = watch.lap();
    warning = coscad::rk4_stability_warning(*setup);
    // Raised as the run starts, as the CLI prints it before the run (a
    // warning filter that makes it an error stops the run).
    if (!warning.empty()) runner.post_warning(warning);
    p.stability_ms = watch.lap();
    r = coscad::simulate(*setup);
    p.simulate_ms = watch.lap();
    p.run_ms = r.wall_time_s * 1e3;
    j = coscad::simulation_to_json(r, true);
    p.json_ms = watch.lap();
    t = coscad::trace_columns(r);
    p.trace_ms = watch.lap();
  });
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
  p.document_ms = watch.lap();
  p.total_ms = p.case_ms + p.stability_ms + p.simulate_ms + p.json_ms + p.trace_ms + p.arrays_ms + p.document_ms;
  last_profile = p;
  return py::make_tuple(std::move(document), std::move(trace));
}

py::object theory(const std::string& path, const py::object& object, const std::vector<std::string>& sets) {
  const json given = case_object(object);
  json j;
  Runner().run([&] { j = coscad::theory_to_json(coscad::theory_case(coscad::case_from_inputs(path, given, sets))); });
  return to_python(j);
}

py::tuple montecarlo(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                     std::size_t samples, std::uint64_t seed, unsigned threads, const py::object& progress) {
  const json given = case_object(object);
  json j;
  std::vector<std::pair<std::string, std::vector<double>>> columns;
  Runner runner(progress);
  runner.run([&] {
    const coscad::Case c = coscad::case_from_inputs(path, given, sets);
    const coscad::MonteCarloOptions o{samples, seed, threads, runner.progress_hook()};
    const std::vector<coscad::CriteriaSample> s = coscad::montecarlo_samples(c, o);
    j = coscad::montecarlo_to_json(c, o, s);
    if (!s.empty()) {
      for (const auto& [name, value] : s.front()) {
        (void)value;
        columns.emplace_back(name, coscad::criterion_values(s, name));
      }
    }
  });
  py::dict per;
  for (auto& [name, values] : columns) per[py::str(name)] = to_array(std::move(values));
  return py::make_tuple(to_python(j), per);
}

py::object sweep(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                 const std::string& key, const std::vector<std::string>& values, std::size_t samples,
                 std::uint64_t seed, unsigned threads, const py::object& progress) {
  const json given = case_object(object);
  Runner runner(progress);
  coscad::SweepOptions o;
  o.key = key;
  o.values = values;
  o.samples = samples;
  o.seed = seed;
  o.threads = threads;
  o.progress = runner.progress_hook();
  json j;
  runner.run([&] { j = coscad::run_sweep(coscad::case_from_inputs(path, given, sets), o); });
  return to_python(j);
}

py::object jump_speed(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                      double resolution_rpm, const py::object& progress) {
  const json given = case_object(object);
  Runner runner(progress);
  const auto hook = runner.progress_hook();
  json j;
  runner.run([&] {
    j = coscad::jump_onset_to_json(
        coscad::find_jump_onset(coscad::case_from_inputs(path, given, sets), resolution_rpm, hook));
  });
  return to_python(j);
}

py::object sensitivity(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                       const std::vector<std::string>& keys, const std::vector<std::string>& criteria, bool jump_speed,
                       double step, double jump_step, bool keep_solver, unsigned threads, const py::object& progress) {
  const json given = case_object(object);
  Runner runner(progress);
  coscad::SensitivityOptions o;
  o.keys = keys;
  o.criteria = criteria;
  o.jump_speed = jump_speed;
  o.relative_step = step;
  o.jump_relative_step = jump_step;
  o.keep_solver = keep_solver;
  o.threads = threads;
  o.progress = runner.progress_hook();
  json j;
  runner.run([&] { j = coscad::sensitivity_to_json(coscad::local_sensitivity(coscad::case_from_inputs(path, given, sets), o)); });
  return to_python(j);
}

// The table specs run_table_suites will run (for progress's total).
std::size_t tables_selected(const std::string& dir, const std::vector<std::string>& suites) {
  const std::filesystem::path specs = std::filesystem::path(dir) / "validation";
  if (!std::filesystem::is_directory(specs)) return 0;  // run_table_suites says so
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(specs)) {
    if (entry.path().extension() != ".toml") continue;
    const std::string suite = coscad::read_spec(entry.path()).suite;
    if (suites.empty() || std::find(suites.begin(), suites.end(), suite) != suites.end()) ++n;
  }
  return n;
}

py::object validate(const std::vector<std::string>& suites, const std::string& data, const py::object& progress) {
  json j;
  Runner runner(progress);
  const auto hook = runner.progress_hook();
  runner.run([&] {
    const std::string dir = data.empty() ? coscad::default_data_dir() : data;
    const std::size_t total = hook ? tables_selected(dir, suites) : 0;
    std::size_t started = 0;
    // Told each table as it starts: the ones before it are done; a
    // cancelled run stops there too.
    const auto on_table = [&](const std::string&) {
      coscad::throw_if_cancelled();
      if (hook) hook(started, total);
      ++started;
    };
    j = coscad::validation_summary_json(coscad::run_table_suites(dir, suites, on_table));
    if (hook) hook(started, total);
  });
  return to_python(j);
}

// coscad profile: the CSV and SVG texts, each also written to its path
// when one is given.
py::tuple profile(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                  const std::string& csv_path, const std::string& svg_path, double step_deg, double roller_at_deg) {
  const json given = case_object(object);
  std::string csv, svg;
  Runner().run([&] {
    const double per_turn = 360.0 / step_deg;
    if (!(step_deg > 0.0 && step_deg <= 1.0) || std::abs(per_turn - std::round(per_turn)) > 1e-9 * per_turn) {
      coscad::throw_input_error("step_deg", "a step in (0, 1] deg that divides 360 deg", coscad::format_number(step_deg));
    }
    if (!(roller_at_deg >= 0.0 && roller_at_deg < 360.0)) {
      coscad::throw_input_error("roller_at_deg", "a cam angle in [0, 360) deg", coscad::format_number(roller_at_deg));
    }
    const coscad::Case c = coscad::case_from_inputs(path, given, sets);
    const coscad::Setup setup = coscad::resolve(c);
    const coscad::CamProgram& program = *setup.program;
    const coscad::CamGeometry g = coscad::make_cam_geometry(c.model.cam);
    const coscad::LiftProfile& lift = setup.machined_lift();
    const std::vector<coscad::ProfileRow> rows = coscad::cam_profile(g, lift, program, step_deg);
    csv = coscad::profile_csv(rows, program, g,
                              setup.excitation.lift ? std::optional(c.lift_error.mode) : std::nullopt);
    svg = coscad::profile_svg(rows, g, coscad::profile_row(g, lift, program, roller_at_deg));
    if (!csv_path.empty()) coscad::write_output(csv_path, csv);
    if (!svg_path.empty()) coscad::write_output(svg_path, svg);
  });
  return py::make_tuple(csv, svg);
}

// coscad lift-error: the CSV text, also written to its path when one is given.
std::string lift_error(const std::string& path, const py::object& object, const std::vector<std::string>& sets,
                       const std::string& csv_path, std::size_t realisations) {
  const json given = case_object(object);
  std::string out;
  Runner().run([&] {
    const coscad::Case base = coscad::case_from_inputs(path, given, sets);
    if (!coscad::is_random(base.lift_error.mode)) {
      coscad::throw_input_error("lift_error.mode", "simulated, inspection_sampled or inspection_like for lift-error",
                                "'" + coscad::to_string(base.lift_error.mode) + "'");
    }
    const coscad::Setup setup = coscad::resolve(base);
    out = coscad::lift_error_csv(base, coscad::lift_error_realisations(setup, realisations));
    if (!csv_path.empty()) coscad::write_output(csv_path, out);
  });
  return out;
}

py::object study(const std::string& name, const std::string& path, const py::object& object,
                 const std::vector<std::string>& sets, std::size_t samples, std::uint64_t seed) {
  const json given = case_object(object);
  json j;
  Runner().run([&] {
    const coscad::Case c = coscad::case_from_inputs(path, given, sets);
    coscad::require_cuttable(coscad::resolve(c));  // as coscad study: the studies' runs need a cam that can be cut
    j = coscad::run_study(name, c, samples, seed);
  });
  return to_python(j);
}

// coscad compare's JSON (without the wall time); the report written to
// report_dir when one is given.
py::object compare(const std::string& results_dir, const std::string& benchmark_dir, const std::string& report_dir,
                   bool require_all) {
  json j;
  Runner().run([&] {
    const std::string bench = benchmark_dir.empty() ? coscad::default_data_dir() + "/benchmark" : benchmark_dir;
    const coscad::BenchmarkComparison cmp = coscad::compare_with_benchmark(bench, results_dir, require_all);
    std::size_t passed = 0, failed = 0, explained = 0;
    std::vector<coscad::CheckResult> all;
    for (const coscad::TableResult& t : cmp.tables) {
      for (const coscad::CheckResult& c : t.checks) {
        (c.passed ? passed : c.explained ? explained : failed) += 1;
        all.push_back(c);
      }
    }
    j = json{{"checks", coscad::checks_to_json(all)}, {"passed", passed}, {"failed", failed}, {"explained", explained}};
    const json cases = coscad::benchmark_cases_json(cmp);
    if (cases.is_object()) j.update(cases);
    if (!report_dir.empty()) {
      coscad::ReportMetadata meta{coscad::version(), -1.0, "coscad benchmark comparison: " + results_dir,
                                  "unknown", "References: data/benchmark/README.md.", {}, {}, {}};
      meta.intro_tables = coscad::benchmark_report_tables(cmp, bench);
      coscad::write_report(report_dir, cmp.tables, meta);
    }
  });
  return to_python(j);
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// coscad plot RUN.json --out DIR.
void plot(const std::string& run_json, const std::string& out_dir) {
  Runner().run([&] {
    if (!std::ifstream(run_json)) {
      coscad::throw_input_error(run_json, "a readable coscad simulate JSON file", "a file that cannot be opened");
    }
    const json run = json::parse(read_text(run_json), nullptr, false);
    if (run.is_discarded() || !run.is_object() || !run.contains("criteria") || !run.contains("case")) {
      coscad::throw_input_error(run_json, "the JSON of coscad simulate --json", "a file that is not one");
    }
    if (!run.contains("trace_csv") || !run["trace_csv"].is_string()) {
      coscad::throw_input_error(run_json, "a run written with --json FILE and --csv FILE (its trace_csv names the CSV)",
                                "no trace_csv");
    }
    const std::filesystem::path csv =
        std::filesystem::path(run_json).parent_path() / run["trace_csv"].get<std::string>();
    if (!std::ifstream(csv)) {
      coscad::throw_input_error(run_json + ": trace_csv", "a readable CSV beside the JSON", "'" + csv.string() + "'");
    }
    coscad::write_run_plots(out_dir, read_text(csv), run, run_json);
  });
}

// "<input>: expected <expected>, got <received>" split into its parts (for
// an InputError whose parts were not kept: a message prefixed on its way up).
std::optional<std::array<std::string, 3>> split_input_message(const std::string& m) {
  const std::size_t e = m.find(": expected ");
  const std::size_t g = m.rfind(", got ");
  if (e == std::string::npos || g == std::string::npos || g < e) return std::nullopt;
  return std::array<std::string, 3>{m.substr(0, e), m.substr(e + 11, g - e - 11), m.substr(g + 6)};
}

}  // namespace

PYBIND11_MODULE(_coscad, m) {
  m.doc() = "coscad engine (use the coscad package)";
  static py::exception<coscad::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<coscad::SolverFailure> solver_error(m, "SolverError", PyExc_RuntimeError);
  for (const char* name : {"key", "expected", "got"}) input_error.attr(name) = py::none();
  for (const char* name : {"time_s", "cam_angle_deg", "state"}) solver_error.attr(name) = py::none();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const coscad::InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error)(py::str(e.what()));
      std::optional<std::array<std::string, 3>> parts;
      if (!e.input.empty()) parts = std::array<std::string, 3>{e.input, e.expected, e.received};
      else parts = split_input_message(e.what());
      if (parts) {
        error.attr("key") = py::str((*parts)[0]);
        error.attr("expected") = py::str((*parts)[1]);
        error.attr("got") = py::str((*parts)[2]);
      }
      PyErr_SetObject(input_error.ptr(), error.ptr());
    } catch (const coscad::SolverFailure& e) {
      py::object error = py::reinterpret_borrow<py::object>(solver_error)(py::str(e.what()));
      if (e.time_s) error.attr("time_s") = py::float_(*e.time_s);
      if (e.cam_angle_deg) error.attr("cam_angle_deg") = py::float_(*e.cam_angle_deg);
      if (!e.state.empty()) error.attr("state") = py::tuple(py::cast(e.state));
      PyErr_SetObject(solver_error.ptr(), error.ptr());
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
  m.def("sensitivity", &sensitivity);
  m.def("validate", &validate);
  m.def("profile", &profile);
  m.def("lift_error", &lift_error);
  m.def("study", &study);
  m.def("compare", &compare);
  m.def("plot", &plot);
  m.def("keys", [] { return to_python(coscad::case_keys_json()); });
  m.def("data_dir", [] { return coscad::data_dir(); });
}
