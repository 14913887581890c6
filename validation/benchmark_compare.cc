#include "validation/benchmark_compare.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/csv_file.h"
#include "engine/json_results.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

namespace fs = std::filesystem;

struct Trace {
  std::vector<double> angle;
  std::map<std::string, std::vector<double>> columns;
};

const std::vector<std::string> kTraceColumns = {"follower_accel_m_per_s2", "contact_force_N", "cam_torque_N_m"};

// The kinematic tier's columns (tier-spec: any subset may be submitted).
const std::vector<std::string> kKinematicColumns = {
    "lift_m",      "velocity_m_per_s", "acceleration_m_per_s2", "jerk_m_per_s3", "pressure_angle_deg",
    "pitch_radius_of_curvature_m",     "surface_radius_of_curvature_m",
    "pitch_x_m",   "pitch_y_m",        "surface_x_m",           "surface_y_m"};

// A column of lengths in millimetres where the kit wants metres:
// "follower_accel_mm_per_s2" for "follower_accel_m_per_s2", "lift_mm" for
// "lift_m".
std::string millimetre_twin(const std::string& name) {
  if (name.size() > 2 && name.compare(name.size() - 2, 2, "_m") == 0) return name + "m";
  const std::size_t at = name.find("_m_");
  return at == std::string::npos ? "" : name.substr(0, at) + "_mm_" + name.substr(at + 3);
}

std::string where(const fs::path& path, int line) { return path.string() + ":" + std::to_string(line); }

// Reads the columns `required` (and cam_angle_deg), and those of
// `optional` that the header has, of a CSV with a header line and optional
// '#' comments; throws InputError with the file, the line and the problem.
Trace read_trace(const fs::path& path, const std::vector<std::string>& required = kTraceColumns,
                 const std::vector<std::string>& optional = {}) {
  std::ifstream in(path);
  if (!in || !fs::is_regular_file(path)) throw_input_error(path.string(), "a readable trace CSV", "no such readable file");
  Trace t;
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> header;
  // The project's one CSV reader (engine/csv_file.h): comments, blank lines,
  // a byte-order mark and CR handled as for every other table.
  for (const CsvRow& row : csv_rows(text.str())) {
    const int number = row.line;
    const std::vector<std::string>& cells = row.fields;
    if (header.empty()) {
      header = cells;
      std::vector<std::string> needed = required;
      needed.insert(needed.begin(), "cam_angle_deg");
      bool any_optional = optional.empty();
      for (const std::string& name : optional) {
        if (std::find(header.begin(), header.end(), name) != header.end()) {
          any_optional = true;
          continue;
        }
        const std::string mm = millimetre_twin(name);
        if (!mm.empty() && std::find(header.begin(), header.end(), mm) != header.end()) {
          throw_input_error(where(path, number) + ": header", "the column " + name + " in metres",
                            "the column " + mm + " in millimetres");
        }
      }
      if (!any_optional) {
        std::string list;
        for (const std::string& name : optional) list += (list.empty() ? "" : ", ") + name;
        throw_input_error(where(path, number) + ": header", "at least one of the columns " + list,
                          "none of them");
      }
      for (const std::string& name : needed) {
        if (std::find(header.begin(), header.end(), name) != header.end()) continue;
        const std::string mm = millimetre_twin(name);
        if (!mm.empty() && std::find(header.begin(), header.end(), mm) != header.end()) {
          throw_input_error(where(path, number) + ": header", "the column " + name + " in metres",
                            "the column " + mm + " in millimetres");
        }
        std::string got = "a header without it";
        if (!cells.empty()) {
          try {
            (void)std::stod(cells[0]);
            got = "numbers, no header line";
          } catch (const std::exception&) {
          }
        }
        throw_input_error(where(path, number) + ": header", "a column named " + name, got);
      }
      continue;
    }
    if (cells.size() != header.size()) {
      throw_input_error(where(path, number), std::to_string(header.size()) + " fields", std::to_string(cells.size()));
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      const bool is_angle = header[i] == "cam_angle_deg";
      const bool is_wanted = std::find(required.begin(), required.end(), header[i]) != required.end() ||
                             std::find(optional.begin(), optional.end(), header[i]) != optional.end();
      if (!is_angle && !is_wanted) continue;
      double x = 0.0;
      try {
        std::size_t used = 0;
        x = std::stod(cells[i], &used);
        if (used != cells[i].size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw_input_error(where(path, number) + ": " + header[i], "a number", "'" + cells[i] + "'");
      }
      if (!std::isfinite(x)) {
        throw_input_error(where(path, number) + ": " + header[i], "a finite number", format_number(x));
      }
      if (is_angle) {
        if (!t.angle.empty() && !(x > t.angle.back())) {
          throw_input_error(where(path, number) + ": cam_angle_deg",
                            "increasing cam angles (after " + format_number(t.angle.back()) + ")", format_number(x));
        }
        t.angle.push_back(x);
      } else {
        t.columns[header[i]].push_back(x);
      }
    }
  }
  if (header.empty()) throw_input_error(path.string() + ": header", "a header line", "an empty file");
  if (t.angle.size() < 2) throw_input_error(path.string(), "at least 2 trace rows", std::to_string(t.angle.size()));
  return t;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin()) - 1;
  const double f = (at - x[i]) / (x[i + 1] - x[i]);
  return y[i] + f * (y[i + 1] - y[i]);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in || !fs::is_regular_file(path)) {
    throw_input_error(path.string(), "a readable criteria JSON file", "no such readable file");
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw_input_error(path.string(), "valid JSON", std::string("a parse error: ") + e.what());
  }
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

// Angles of the trace that the reference's cycle needs: from its first to
// its last sample (a grid step of slack at each end).
void check_coverage(const fs::path& path, const Trace& got, const Trace& ref) {
  const double step = ref.angle[1] - ref.angle[0];
  if (got.angle.front() > ref.angle.front() + step || got.angle.back() < ref.angle.back() - step) {
    throw_input_error(path.string() + ": cam_angle_deg",
                      "angles covering the cycle, " + format_number(ref.angle.front()) + " to " +
                          format_number(ref.angle.back()) + " deg",
                      format_number(got.angle.front()) + " to " + format_number(got.angle.back()) + " deg");
  }
}

// A trace a thousand times the reference (metres written as millimetres).
void check_units(const fs::path& path, const Trace& got, const Trace& ref) {
  const std::string column = "follower_accel_m_per_s2";
  double g = 0.0, r = 0.0;
  for (double v : got.columns.at(column)) g = std::max(g, std::abs(v));
  for (double v : ref.columns.at(column)) r = std::max(r, std::abs(v));
  if (r > 0.0 && g / r > 300.0 && g / r < 3000.0) {
    throw_input_error(path.string() + ": " + column, "m/s^2 (largest |value| near " + fmt(r) + ")",
                      fmt(g) + ", about 1000 times larger: millimetres where metres are expected");
  }
}

bool on_kit_grid(const Trace& got, const Trace& ref) {
  if (got.angle.size() != ref.angle.size()) return false;
  for (std::size_t i = 0; i < got.angle.size(); ++i) {
    if (std::abs(got.angle[i] - ref.angle[i]) > 1e-6) return false;
  }
  return true;
}

std::optional<double> number_at(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* v = json_at(j, dotted);
  if (v && v->is_number()) return v->get<double>();
  return std::nullopt;
}

void add_check(BenchmarkCaseSummary& s, TableResult& out, const CheckResult& c, std::optional<double> share) {
  (c.passed ? s.passed : s.failed) += 1;
  if (c.relative_deviation) {
    s.largest_deviation = std::max(s.largest_deviation.value_or(0.0), std::abs(*c.relative_deviation));
  }
  if (share) s.largest_tolerance_share = std::max(s.largest_tolerance_share.value_or(0.0), *share);
  out.checks.push_back(c);
}

// j[key], or null when j is not an object or lacks it (a reduced tier's
// reference may have no grid criteria, say).
const nlohmann::json& member(const nlohmann::json& j, const std::string& key) {
  static const nlohmann::json none;
  if (!j.is_object()) return none;
  const auto it = j.find(key);
  return it == j.end() ? none : *it;
}

CheckResult make_check(const std::string& name, const std::string& what, const std::string& provenance,
                       const Tolerance& t) {
  CheckResult c;
  c.id = name + "." + what;
  c.suite = "benchmark";
  c.quantity = what;
  c.provenance = provenance;
  c.tolerance = t;
  return c;
}

// A number against the reference under |x - r| <= max(atol, rtol |r|).
void number_check(BenchmarkCaseSummary& summary, TableResult& out, CheckResult c, double ref_value,
                  std::optional<double> x, const std::string& uncertainty = "") {
  c.reference = fmt(ref_value) + uncertainty;
  std::optional<double> share;
  if (x) {
    c.computed = fmt(*x);
    if (ref_value != 0.0) c.relative_deviation = (*x - ref_value) / std::abs(ref_value);
    c.passed = within(*x, ref_value, c.tolerance);
    const double allowed = std::max(c.tolerance.atol, c.tolerance.rtol * std::abs(ref_value));
    share = allowed > 0.0 ? std::abs(*x - ref_value) / allowed : (*x == ref_value ? 0.0 : std::numeric_limits<double>::infinity());
  } else {
    c.computed = "missing";
  }
  add_check(summary, out, c, share);
}

// A reduced tier's quantity `q` of `sub` (dotted): scored when given as a
// number, failed when given as anything else, listed as not submitted
// (under `label`) when absent.
void subset_check(BenchmarkCaseSummary& summary, TableResult& out, const CheckResult& c, double ref_value,
                  const nlohmann::json& sub, const std::string& q, const std::string& label) {
  const nlohmann::json* v = json_at(sub, q);
  if (!v) {
    summary.not_submitted.push_back(label);
    return;
  }
  if (!v->is_number()) {
    CheckResult bad = c;
    bad.reference = fmt(ref_value);
    bad.computed = "not a number: " + v->dump();
    add_check(summary, out, bad, std::nullopt);
    return;
  }
  number_check(summary, out, c, ref_value, v->get<double>());
}

// The reduced tiers' own quantities (tier-spec): the flights of the
// reported cycle flight by flight, the separation speed and the residual
// vibration on the dwell after the rise; each where the reference has it.
void score_reduced(const std::string& name, const nlohmann::json& ref_json, const nlohmann::json& sub,
                   TableResult& out, BenchmarkCaseSummary& summary) {
  const BenchmarkTolerances& tol = benchmark_tolerances();
  const std::string prov = "data/benchmark/reference/" + name + ".json, ";
  const nlohmann::json& ref_flights = member(ref_json, "flights");
  if (ref_flights.is_array()) {
    const nlohmann::json& got = member(sub, "flights");
    if (!got.is_array()) {
      summary.not_submitted.push_back("flights");
    } else if (ref_flights.empty() || got.empty()) {
      CheckResult c = make_check(name, "flights.count", prov + "flights", tol.exact);
      c.quantity = "number of flights";
      c.reference = std::to_string(ref_flights.size());
      c.computed = std::to_string(got.size());
      c.passed = ref_flights.size() == got.size();
      add_check(summary, out, c, std::nullopt);
    } else {
      const std::size_t n = std::min(ref_flights.size(), got.size());
      for (std::size_t i = 0; i < n; ++i) {
        const std::string f = "flights." + std::to_string(i + 1) + ".";
        for (const auto& [q, t] : {std::pair{"lift_off.cam_angle_deg", tol.lift_off_angle},
                                   std::pair{"duration_deg", tol.flight_duration},
                                   std::pair{"separation_max_m", tol.separation_max},
                                   std::pair{"recontact_velocity_m_per_s", tol.recontact_velocity}}) {
          const std::optional<double> r = number_at(ref_flights[i], q);
          if (!r) continue;
          subset_check(summary, out, make_check(name, f + q, prov + "flights", t), *r, got[i], q, f + q);
        }
      }
      for (std::size_t i = n; i < ref_flights.size(); ++i) {
        summary.not_submitted.push_back("flights." + std::to_string(i + 1));
      }
    }
  }
  if (const std::optional<double> r = number_at(ref_json, "separation_speed_rpm")) {
    subset_check(summary, out,
                 make_check(name, "separation_speed_rpm", prov + "separation_speed_rpm", tol.separation_speed), *r,
                 sub, "separation_speed_rpm", "separation_speed_rpm");
  }
  const nlohmann::json& vib = member(ref_json, "residual_vibration");
  if (vib.is_object()) {
    for (const auto& [q, t] : {std::pair{"amplitude_m", tol.vibration_amplitude},
                               std::pair{"frequency_Hz", tol.vibration_frequency}}) {
      const std::optional<double> r = number_at(vib, q);
      if (!r) continue;
      const std::string label = std::string("residual_vibration.") + q;
      subset_check(summary, out, make_check(name, label, prov + "residual_vibration", t), *r, sub, label, label);
    }
  }
}

void read_cost(const nlohmann::json& sub, BenchmarkCaseSummary& summary) {
  // Cost, as the tool reports it: a "cost" object, or coscad's "solver".
  const nlohmann::json& cost = sub.contains("cost") ? sub["cost"] : sub.contains("solver") ? sub["solver"] : sub;
  summary.cpu_time_s = number_at(cost, "cpu_time_s");
  if (!summary.cpu_time_s) summary.cpu_time_s = number_at(cost, "wall_time_s");
  summary.steps = number_at(cost, "steps");
  summary.rhs_evaluations = number_at(cost, "rhs_evaluations");
}

// A submission that says its tier (write_results.py writes it) must say
// the case's: a kinematic export submitted under a dynamic case's name, say.
void check_tier(const std::string& name, const std::string& tier, const nlohmann::json& sub, TableResult& out,
                BenchmarkCaseSummary& summary) {
  const nlohmann::json& given = member(sub, "tier");
  if (given.is_null()) return;
  CheckResult c = make_check(name, "tier", "data/benchmark/reference/" + name + ".json, tier",
                             benchmark_tolerances().exact);
  c.reference = tier;
  c.computed = given.is_string() ? given.get<std::string>() : given.dump();
  c.passed = c.computed == c.reference;
  add_check(summary, out, c, std::nullopt);
}

// The kinematic tier: every submitted column against the reference's, at
// the reference's angles (the submission interpolated linearly), RMS and
// largest difference over the reference column's largest |value| (for a
// column that is zero throughout, the jerk of constant-acceleration motion,
// the acceleration's scale times w). The columns that step where the
// program's pieces meet are not scored at those angles
// (sampling.breaks_deg): the value there is one side's by convention.
void score_kinematic_case(const std::string& name, const fs::path& bench, const fs::path& results,
                          TableResult& out, BenchmarkCaseSummary& summary) {
  const BenchmarkTolerances& tol = benchmark_tolerances();
  const Trace ref = read_trace(bench / "reference" / (name + ".csv"), kKinematicColumns);
  const nlohmann::json ref_json = read_json(bench / "reference" / (name + ".json"));
  const fs::path csv = results / (name + ".csv");
  const fs::path json_path = results / (name + ".json");
  if (fs::exists(json_path)) {
    try {
      const nlohmann::json sub = read_json(json_path);
      read_cost(sub, summary);
      check_tier(name, "kinematics", sub, out, summary);
    } catch (const InputError& e) {
      CheckResult c = make_check(name, "cost", "the submission's " + name + ".json", tol.exact);
      c.reference = "present";
      c.computed = e.what();
      add_check(summary, out, c, std::nullopt);
    }
  }
  Trace got;
  try {
    if (!fs::exists(csv)) throw_input_error(csv.string(), "the kinematic columns of the case", "no such file");
    got = read_trace(csv, {}, kKinematicColumns);
    // A cam is periodic: an export from 0 deg that stops one of its own
    // steps short of 360 (0, 1, ..., 359) closes on its first row.
    double largest_step = 0.0;
    for (std::size_t i = 1; i < got.angle.size(); ++i) {
      largest_step = std::max(largest_step, got.angle[i] - got.angle[i - 1]);
    }
    if (std::abs(got.angle.front()) < 1e-9 && got.angle.back() < 360.0 &&
        got.angle.back() >= 360.0 - largest_step - 1e-9) {
      got.angle.push_back(360.0);
      for (auto& [column, values] : got.columns) values.push_back(values.front());
    }
    check_coverage(csv, got, ref);
  } catch (const InputError& e) {
    CheckResult c = make_check(name, "trace", "data/benchmark/reference/" + name, tol.exact);
    c.reference = "present";
    c.computed = e.what();
    add_check(summary, out, c, std::nullopt);
    return;
  }
  std::vector<double> breaks;
  for (const auto& b : member(member(ref_json, "sampling"), "breaks_deg")) breaks.push_back(b.get<double>());
  std::vector<std::string> one_sided;
  for (const auto& c : member(member(ref_json, "sampling"), "one_sided_at_breaks")) {
    one_sided.push_back(c.get<std::string>());
  }
  const double omega = number_at(member(ref_json, "case"), "speed_rpm").value_or(0.0) * 2.0 * std::numbers::pi / 60.0;
  auto scale_of = [&](const std::string& column) {
    double scale = 0.0;
    for (double v : ref.columns.at(column)) scale = std::max(scale, std::abs(v));
    return scale;
  };
  // A submission whose every angle is a reference angle (an export every
  // 1, 0.5, 0.2 or 0.1 deg) is compared at its own angles, with no
  // interpolation; any other grid is interpolated at the reference's.
  const double ref_step = ref.angle[1] - ref.angle[0];
  std::vector<std::size_t> got_index(got.angle.size(), SIZE_MAX);
  bool on_grid = true;
  for (std::size_t k = 0; k < got.angle.size(); ++k) {
    const double n = std::round((got.angle[k] - ref.angle.front()) / ref_step);
    if (std::abs(got.angle[k] - (ref.angle.front() + n * ref_step)) > 1e-6) {
      on_grid = false;
      break;
    }
    if (n >= 0.0 && n < static_cast<double>(ref.angle.size())) got_index[k] = static_cast<std::size_t>(n);
  }
  summary.sampling = on_grid ? "submitted angles" : "interpolated at the kit grid";
  for (const std::string& column : kKinematicColumns) {
    if (!got.columns.count(column)) {
      summary.not_submitted.push_back(column);
      continue;
    }
    const std::vector<double>& r = ref.columns.at(column);
    double scale = scale_of(column);
    std::string scale_note = "scale " + fmt(scale);
    if (scale == 0.0 && column == "jerk_m_per_s3") {
      scale = scale_of("acceleration_m_per_s2") * omega;
      scale_note = "zero throughout; scale " + fmt(scale) + " = acceleration scale x w";
    }
    const bool skip_breaks = std::find(one_sided.begin(), one_sided.end(), column) != one_sided.end();
    const std::vector<double>& g = got.columns.at(column);
    auto is_break = [&](double lo, double hi) {
      return std::any_of(breaks.begin(), breaks.end(), [&](double b) { return b > lo - 1e-6 && b < hi + 1e-6; });
    };
    double sq = 0.0, worst = 0.0, gmax = 0.0;
    std::size_t used = 0, skipped = 0;
    auto add = [&](double value, double reference) {
      gmax = std::max(gmax, std::abs(value));
      sq += (value - reference) * (value - reference);
      worst = std::max(worst, std::abs(value - reference));
      ++used;
    };
    if (on_grid) {
      // Each submitted angle is a reference angle: compared there, as given.
      for (std::size_t k = 0; k < got.angle.size(); ++k) {
        if (got_index[k] == SIZE_MAX) continue;
        if (skip_breaks && is_break(got.angle[k], got.angle[k])) {
          ++skipped;
          continue;
        }
        add(g[k], r[got_index[k]]);
      }
    } else {
      // At each reference angle, the submission interpolated linearly;
      // where the interval used holds a break (at an end or inside), a
      // stepping column's interpolation mixes the two sides: not scored.
      for (std::size_t i = 0; i < ref.angle.size(); ++i) {
        const double a = ref.angle[i];
        const std::size_t j = std::min<std::size_t>(
            static_cast<std::size_t>(std::max<std::ptrdiff_t>(
                std::upper_bound(got.angle.begin(), got.angle.end(), a) - got.angle.begin() - 1, 0)),
            got.angle.size() - 2);
        const bool exact = std::abs(got.angle[j] - a) < 1e-9;
        if (skip_breaks && is_break(exact ? a : got.angle[j], exact ? a : got.angle[j + 1])) {
          ++skipped;
          continue;
        }
        add(interpolate(got.angle, g, a), r[i]);
      }
    }
    if (scale > 0.0 && gmax / scale > 300.0 && gmax / scale < 3000.0) {
      CheckResult c = make_check(name, "trace." + column + ".units", "data/benchmark/reference/" + name + ".csv",
                                 tol.exact);
      c.reference = "largest |value| near " + fmt(scale);
      c.computed = fmt(gmax) + ", about 1000 times larger: millimetres where metres are expected";
      add_check(summary, out, c, std::nullopt);
      continue;
    }
    const double rms = std::sqrt(sq / static_cast<double>(std::max<std::size_t>(used, 1)));
    for (const auto& [norm, value, t] :
         {std::tuple{"rms", rms, tol.kinematic_rms}, std::tuple{"max", worst, tol.kinematic_max}}) {
      CheckResult c = make_check(name, "trace." + column + "." + norm, "data/benchmark/reference/" + name + ".csv",
                                 t);
      c.quantity = std::string(norm) + " |difference| of " + column;
      c.reference = "0 (" + scale_note + ", " + std::to_string(used) + " samples" +
                    (skipped ? ", " + std::to_string(skipped) + " at breaks not scored" : "") + ")";
      c.computed = fmt(value);
      c.relative_deviation = scale > 0.0 ? value / scale : 0.0;
      c.passed = value <= t.rtol * scale;
      add_check(summary, out, c, scale > 0.0 ? value / (t.rtol * scale) : 0.0);
    }
  }
}

// `subset`: a reduced tier, where a submission may omit the traces or any
// criterion (listed as not submitted), and the reference may lack them.
void score_case(const std::string& name, const fs::path& bench, const fs::path& results, TableResult& out,
                BenchmarkCaseSummary& summary, bool subset) {
  const BenchmarkTolerances& tol = benchmark_tolerances();
  const fs::path ref_csv = bench / "reference" / (name + ".csv");
  const bool ref_has_trace = !subset || fs::exists(ref_csv);
  const Trace ref = ref_has_trace ? read_trace(ref_csv) : Trace{};
  const nlohmann::json ref_json = read_json(bench / "reference" / (name + ".json"));
  auto problem = [&](const std::string& what, const std::string& why) {
    CheckResult c;
    c.id = name + "." + what;
    c.suite = "benchmark";
    c.quantity = what;
    c.provenance = "data/benchmark/reference/" + name;
    c.reference = "present";
    c.computed = why;
    c.tolerance = tol.exact;
    add_check(summary, out, c, std::nullopt);
  };
  const fs::path csv = results / (name + ".csv");
  Trace got;
  bool have_trace = false;
  if (!ref_has_trace) {
  } else if (subset && !fs::exists(csv)) {
    summary.not_submitted.push_back("traces");
  } else try {
    got = read_trace(csv);
    check_coverage(csv, got, ref);
    check_units(csv, got, ref);
    have_trace = true;
  } catch (const InputError& e) {
    problem("trace", e.what());
  }
  if (have_trace) {
    for (const std::string& column : kTraceColumns) {
      const std::vector<double>& r = ref.columns.at(column);
      double scale = 0.0, sq = 0.0, worst = 0.0;
      for (double v : r) scale = std::max(scale, std::abs(v));
      for (std::size_t i = 0; i < ref.angle.size(); ++i) {
        const double d = interpolate(got.angle, got.columns.at(column), ref.angle[i]) - r[i];
        sq += d * d;
        worst = std::max(worst, std::abs(d));
      }
      const double rms = std::sqrt(sq / static_cast<double>(ref.angle.size()));
      for (const auto& [norm, value, t] :
           {std::tuple{"rms", rms, tol.trace_rms}, std::tuple{"max", worst, tol.trace_max}}) {
        CheckResult c;
        c.id = name + ".trace." + column + "." + norm;
        c.suite = "benchmark";
        c.quantity = std::string(norm) + " |difference| of " + column;
        c.provenance = "data/benchmark/reference/" + name + ".csv";
        c.reference = "0 (scale " + fmt(scale) + ")";
        c.computed = fmt(value);
        c.relative_deviation = value / scale;
        c.tolerance = t;
        c.passed = value <= t.rtol * scale;
        add_check(summary, out, c, value / (t.rtol * scale));
      }
    }
  }
  const fs::path json_path = results / (name + ".json");
  nlohmann::json sub;
  if (subset && !fs::exists(json_path)) {
    summary.not_submitted.push_back(name + ".json (criteria, flights, separation speed, vibration)");
    return;
  }
  try {
    sub = read_json(json_path);
  } catch (const InputError& e) {
    problem("criteria", e.what());
    return;
  }
  read_cost(sub, summary);
  check_tier(name, summary.tier, sub, out, summary);
  if (subset) score_reduced(name, ref_json, sub, out, summary);
  // Derived values, when submitted: what a port checks first.
  if (sub.contains("derived") && ref_json.contains("derived")) {
    for (const auto& [key, r] : member(ref_json, "derived").items()) {
      if (!r.is_number()) continue;
      const std::optional<double> x = number_at(sub["derived"], key);
      CheckResult c;
      c.id = name + ".derived." + key;
      c.suite = "benchmark";
      c.quantity = "derived." + key;
      c.provenance = "data/benchmark/reference/" + name + ".json, derived";
      c.reference = fmt(r.get<double>());
      c.computed = x ? fmt(*x) : "missing";
      c.tolerance = tol.derived;
      std::optional<double> share;
      if (x) {
        c.relative_deviation = (*x - r.get<double>()) / std::abs(r.get<double>());
        c.passed = within(*x, r.get<double>(), tol.derived);
        share = std::abs(*c.relative_deviation) / tol.derived.rtol;
      }
      add_check(summary, out, c, share);
    }
  }
  // Which reference the criteria meet: the submission's own extrema, or its
  // criteria on the kit grid, meet the like; criteria on any other grid
  // meet the grid-independent extrema.
  const bool own_extrema = sub.contains("extrema");
  const bool kit_grid = have_trace && on_kit_grid(got, ref);
  const nlohmann::json& criteria = own_extrema ? sub["extrema"] : sub.contains("criteria") ? sub["criteria"] : sub;
  const bool use_grid = !own_extrema && kit_grid;
  const nlohmann::json& ref_numbers = member(ref_json, use_grid ? "criteria" : "extrema");
  const nlohmann::json& ref_uncertainty = member(member(ref_json, "uncertainty"), use_grid ? "criteria" : "extrema");
  summary.sampling = use_grid ? "kit grid" : "extrema";
  const std::string basis = use_grid ? "criteria (0.1 deg kit grid)" : "extrema (dense output)";
  const std::vector<std::pair<std::string, Tolerance>> names = {
      {"rms_deviation_m_per_s2", tol.rms_deviation}, {"contact_force_N.rise_max", tol.force},
      {"contact_force_N.rise_min", tol.force},       {"contact_force_N.upper_dwell_max", tol.force},
      {"contact_force_N.return_max", tol.force},     {"contact_force_N.return_min", tol.force},
      {"cam_torque_N_m.rise_max", tol.force},        {"cam_torque_N_m.return_min", tol.force},
      {"jump.rise", tol.exact},                      {"jump.return", tol.exact}};
  for (const auto& [q, t0] : names) {
    const bool is_jump = q.rfind("jump.", 0) == 0;
    const nlohmann::json* r = json_at(is_jump ? member(ref_json, "criteria") : ref_numbers, q);
    if (!r) continue;  // not defined for this program (no upper dwell, say)
    const nlohmann::json* given =
        json_at(is_jump && own_extrema && sub.contains("criteria") ? sub["criteria"] : criteria, q);
    if (subset && !given) {
      summary.not_submitted.push_back("criteria." + q);
      continue;
    }
    const nlohmann::json* v = json_at(is_jump && own_extrema && sub.contains("criteria") ? sub["criteria"] : criteria, q);
    CheckResult c;
    c.id = name + ".criteria." + q;
    c.suite = "benchmark";
    c.quantity = "criteria." + q;
    c.provenance = "data/benchmark/reference/" + name + ".json, " + (is_jump ? "criteria" : basis);
    c.tolerance = t0;
    std::optional<double> share;
    if (r->is_boolean()) {
      c.reference = r->get<bool>() ? "true" : "false";
      c.computed = v && v->is_boolean() ? (v->get<bool>() ? "true" : "false") : "missing";
      c.passed = c.computed == c.reference;
    } else {
      const double ref_value = r->get<double>();
      c.reference = fmt(ref_value);
      if (const std::optional<double> u = number_at(ref_uncertainty, q)) c.reference += " +- " + fmt(*u);
      if (v && v->is_number()) {
        const double x = v->get<double>();
        c.computed = fmt(x);
        if (ref_value != 0.0) c.relative_deviation = (x - ref_value) / std::abs(ref_value);
        Tolerance t = t0;
        if (ref_value == 0.0) t.atol = tol.zero_force_atol_N;
        c.tolerance = t;
        c.passed = within(x, ref_value, t);
        share = std::abs(x - ref_value) / std::max(t.atol, t.rtol * std::abs(ref_value));
      } else {
        c.computed = "missing";
      }
    }
    add_check(summary, out, c, share);
  }
}

}  // namespace

const BenchmarkTolerances& benchmark_tolerances() {
  static const BenchmarkTolerances t{
      {0.005, 0.0, "trace RMS difference within 0.5 % of the reference's largest |value|: coscad's RK4, RK45 and "
                   "CVODE agree within 0.05 %"},
      {0.02, 0.0, "trace maximum difference within 2 % of the reference's largest |value|: impacts after a "
                  "lift-off are narrow in angle"},
      {0.005, 0.0, "contact forces and torques within 0.5 %, the cross-solver tolerance of the validation"},
      {0.02, 0.0, "RMS deviation within 2 %, the cross-solver tolerance of the validation"},
      {0.0, 0.0, "the same verdict"},
      {1e-4, 0.0, "derived values within 0.01 %: closed forms and a quadrature of the profile (coscad's and the "
                  "independent Python model's agree within 1e-12)"},
      15.0,
      {0.0, 0.1, "lift-off angle within 0.1 deg, one step of the kit's output grid: a time-stepping impact engine "
                 "sees the lift-off within its step; event-locating solvers agree within 1e-4 deg"},
      {0.01, 0.1, "flight duration within 1 % or 0.1 deg: both ends located, each within the lift-off's "
                  "tolerance"},
      {0.02, 0.0, "largest separation within 2 %: the top of the free flight, second order in the lift-off's "
                  "error"},
      {0.02, 0.0, "re-contact velocity within 2 %: the gap's slope where it closes, first order in the "
                  "re-contact angle's error on a steep approach"},
      {0.005, 0.0, "separation speed within 0.5 %: at least 10 times the reference's bisection resolution "
                   "(its sampling) and 5 times the 0.1 % agreement of an impact engine on a rigid cam"},
      {0.02, 0.0, "residual vibration amplitude within 2 %: a peak of a lightly damped oscillation on the "
                  "dwell, sampled by the tool's own grid"},
      {0.01, 0.0, "residual vibration frequency within 1 %: from the zero crossings over the whole dwell"},
      {1e-5, 0.0, "RMS difference within 1e-5 of the column's largest |value|: closed forms in double "
                  "precision agree within 1e-12, an export to 6 digits is inside, a wrong law constant is not"},
      {1e-4, 0.0, "largest difference within 1e-4 of the column's largest |value|: as the RMS, one sample "
                  "at a time"}};
  return t;
}

const std::vector<std::string>& benchmark_tiers() {
  static const std::vector<std::string> tiers = {"full", "one_mass", "two_mass", "kinematics"};
  return tiers;
}

BenchmarkComparison compare_with_benchmark(const std::string& benchmark_dir, const std::string& results_dir,
                                           bool require_all) {
  const fs::path bench(benchmark_dir);
  if (!fs::is_directory(bench / "cases")) {
    throw_input_error("benchmark folder '" + benchmark_dir + "'", "a folder with cases/ and reference/", "no cases/");
  }
  if (!fs::is_directory(results_dir)) {
    throw_input_error("RESULTS_DIR '" + results_dir + "'", "a folder of NAME.csv and NAME.json per case", "no such folder");
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(bench / "cases")) {
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  BenchmarkComparison out;
  for (const std::string& n : names) {
    BenchmarkCaseSummary s;
    s.name = n;
    // The reference names its tier (tier-spec); a kit file without one is
    // a broken kit, not a full-tier case by default.
    const fs::path ref_path = bench / "reference" / (n + ".json");
    const nlohmann::json ref = read_json(ref_path);
    const nlohmann::json& tier = member(ref, "tier");
    const auto& tiers = benchmark_tiers();
    if (!tier.is_string() || std::find(tiers.begin(), tiers.end(), tier.get<std::string>()) == tiers.end()) {
      throw_input_error(ref_path.string() + ": tier", "one of full one_mass two_mass kinematics",
                        tier.is_null() ? "no tier" : tier.dump());
    }
    s.tier = tier.get<std::string>();
    const fs::path dir(results_dir);
    s.submitted = fs::exists(dir / (n + ".csv")) || fs::exists(dir / (n + ".json"));
    if (s.submitted || require_all) {
      TableResult t{n, "benchmark case " + n + " (" + s.tier + " tier)", "benchmark", "cases/" + n + ".toml", {}};
      if (s.submitted) {
        if (s.tier == "kinematics") {
          score_kinematic_case(n, bench, dir, t, s);
        } else {
          score_case(n, bench, dir, t, s, s.tier != "full");
        }
      } else {
        CheckResult c;
        c.id = n + ".submitted";
        c.suite = "benchmark";
        c.quantity = "submission";
        c.provenance = "--require-all";
        c.reference = n + ".csv and " + n + ".json";
        c.computed = "not submitted";
        c.tolerance = benchmark_tolerances().exact;
        add_check(s, t, c, std::nullopt);
      }
      out.tables.push_back(std::move(t));
    }
    out.cases.push_back(std::move(s));
  }
  for (const std::string& tier : benchmark_tiers()) {
    BenchmarkTierSummary ts;
    ts.tier = tier;
    auto add = [](std::optional<double>& sum, const std::optional<double>& v) {
      if (v) sum = sum.value_or(0.0) + *v;
    };
    for (const BenchmarkCaseSummary& c : out.cases) {
      if (c.tier != tier) continue;
      ++ts.cases;
      if (!c.submitted) {
        if (require_all) ++ts.failed;
        continue;
      }
      ++ts.submitted;
      ++(c.failed ? ts.failed : ts.passed);
      if (c.largest_tolerance_share && *c.largest_tolerance_share > ts.largest_tolerance_share.value_or(-1.0)) {
        ts.largest_tolerance_share = c.largest_tolerance_share;
        ts.worst_case = c.name;
      }
      add(ts.cpu_time_s, c.cpu_time_s);
      add(ts.steps, c.steps);
      add(ts.rhs_evaluations, c.rhs_evaluations);
    }
    if (ts.cases) out.tiers.push_back(ts);
  }
  return out;
}

}  // namespace coscad
