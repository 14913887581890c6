#include "engine/sensitivity.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/jump_speed.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/input_error.h"
#include "reports/printf_string.h"

namespace coscad {
namespace {

// The tight tolerance of every run: the solver's own error must stay well
// below the change a step of 1e-3 x makes (a criterion's relative change
// ~1e-3 x its elasticity); at rtol 1e-10 the criteria repeat to ~1e-9.
constexpr double kRtol = 1e-10;
constexpr double kAtol = 1e-13;
// Halvings of the step tried before a key is said to have no room for one.
constexpr int kMaxHalvings = 30;


bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// The grid quantity whose extremum a criterion is (criteria.h), or none for
// a criterion that is not one sample's value.
using Field = std::optional<double> (*)(const SystemSample&, double omega);
Field extremum_field(const std::string& name) {
  if (starts_with(name, "contact_force_N.")) {
    return [](const SystemSample& s, double) -> std::optional<double> { return s.contact_force_N; };
  }
  if (starts_with(name, "cam_torque_N_m.")) {
    return [](const SystemSample& s, double) -> std::optional<double> { return s.cam_torque_N_m; };
  }
  if (name == "contact_stress_Pa.max") {
    return [](const SystemSample& s, double) -> std::optional<double> { return s.contact_stress_Pa; };
  }
  if (name == "spring_margin.min") {
    return [](const SystemSample& s, double) -> std::optional<double> { return s.spring_margin(); };
  }
  if (name == "speed_variation_pct") {
    // As compute_criteria forms it, so the nominal's value is found exactly.
    return [](const SystemSample& s, double omega) -> std::optional<double> {
      return 100.0 * std::abs(s.cam_speed_rad_per_s - omega) / omega;
    };
  }
  return nullptr;
}

// The first grid sample whose quantity is the criterion's value (the
// criterion is that sample's value, to the bit).
std::optional<std::size_t> argmax_index(const SimulationResult& r, Field field, double value) {
  const double omega = r.derived.omega_rad_per_s;
  for (std::size_t i = 0; i < r.cycle.size(); ++i) {
    const std::optional<double> v = field(r.cycle[i], omega);
    if (v && *v == value) return i;
  }
  return std::nullopt;
}

double cam_angle_deg(const SystemSample& s) {
  double a = std::fmod(s.cam_angle_rad, 2.0 * std::numbers::pi);
  if (a < 0.0) a += 2.0 * std::numbers::pi;
  return a * 180.0 / std::numbers::pi;
}

// What one perturbed run gives for each criterion: the value (at the
// nominal's sample for an extremum) and, for an extremum, its own argmax.
struct Reading {
  std::vector<double> value;
  std::vector<double> own;  // the run's own criterion (its own argmax)
  std::vector<std::optional<double>> moved_to_deg;  // set where its own argmax is elsewhere
};

struct Nominal {
  SimulationResult run;
  CriteriaSample criteria;
  std::vector<Field> field;                       // per criterion, or null
  std::vector<std::optional<std::size_t>> index;  // per criterion, the argmax sample
};

Reading read_run(const SimulationResult& r, const Nominal& n, const std::vector<std::string>& names) {
  const CriteriaSample s = criteria_by_name(r.criteria);
  Reading out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k] == kJumpOnsetCriterion) {
      out.value.push_back(0.0), out.own.push_back(0.0), out.moved_to_deg.emplace_back();
      continue;
    }
    const double own = criterion_value(s, names[k]);
    std::optional<double> moved;
    double v = own;
    if (n.index[k] && r.cycle.size() == n.run.cycle.size()) {
      const std::optional<double> at = n.field[k](r.cycle[*n.index[k]], r.derived.omega_rad_per_s);
      if (at) v = *at;
      const std::optional<std::size_t> i = argmax_index(r, n.field[k], own);
      if (!at || (i && *i != *n.index[k])) moved = i ? cam_angle_deg(r.cycle[*i]) : std::nan("");
    }
    out.value.push_back(v);
    out.own.push_back(own);
    out.moved_to_deg.push_back(moved);
  }
  return out;
}

double number_value(const Case& c, const std::string& key) {
  for (const auto& [k, v] : resolved_case_values(c)) {
    if (k != key) continue;
    if (const double* d = std::get_if<double>(&v); d && !is_integer_key(key)) return *d;
    throw_input_error("--keys " + key, "a numeric case key (not an integer, text, flag or list)",
                      "a key of another type");
  }
  throw_input_error("--keys", "a case key of `coscad keys` (a number)", "'" + key + "'");
}

Case with_value(const Case& c, const std::string& key, double v) {
  Case out = c;
  apply_case_value(out, key, CaseValue(v), "--keys");
  check_case(out);
  return out;
}

// The step h for key at x: relative_step |x|, halved until x +- h are both
// accepted by the registry (and the case's own cross-key checks).
double step_for(const Case& c, const std::string& key, double x, double relative) {
  double h = relative * std::abs(x);
  for (int i = 0; i < kMaxHalvings; ++i, h *= 0.5) {
    try {
      with_value(c, key, x + h);
      with_value(c, key, x - h);
      return h;
    } catch (const InputError&) {
    }
  }
  throw_input_error("--keys " + key, "a value with room for a step of " + format_number(relative) +
                                         " x the value inside the key's range",
                    format_number(x));
}

const std::array<double, 4> kOffsets{1.0, -1.0, 0.5, -0.5};  // of h: D(h) from 0, 1; D(h/2) from 2, 3

}  // namespace

Case sensitivity_case(const Case& c, const SensitivityOptions& o) {
  Case out = c;
  if (!o.keep_solver) {
    out.solver.method = SolverMethod::rk45;
    out.solver.rtol = kRtol;
    out.solver.atol = kAtol;
  }
  return out;
}

std::vector<std::string> default_sensitivity_keys(const Case& c) {
  static const std::vector<std::string> prefixes{"cam.", "camshaft.", "follower.", "spring."};
  static const std::vector<std::string> left_out{"cam.pressure_angle_limit_deg", "cam.contact_allowable_stress_Pa",
                                                 "cam.contact_radius_cap_m"};
  static const std::vector<std::string> tolerances{"lift_error.size_tolerance_m", "lift_error.waviness_sd_m",
                                                   "lift_error.waviness_sd_dwell_m"};
  std::vector<std::string> keys;
  for (const auto& [name, v] : resolved_case_values(c)) {
    const std::string& k = name;  // a lambda below reads it (clang 14 cannot capture a structured binding)
    const double* d = std::get_if<double>(&v);
    if (!d || *d == 0.0 || is_integer_key(k)) continue;
    if (std::find(left_out.begin(), left_out.end(), k) != left_out.end()) continue;
    const bool physical = k == "speed_rpm" || k == "program.lift_m" ||
                          std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return starts_with(k, p); });
    const bool tolerance = c.lift_error.mode == LiftErrorMode::simulated &&
                           std::find(tolerances.begin(), tolerances.end(), k) != tolerances.end();
    if (physical || tolerance) keys.push_back(k);
  }
  return keys;
}

SensitivityResult local_sensitivity(const Case& input, const SensitivityOptions& o) {
  if (!(o.relative_step > 0.0 && o.relative_step <= 0.1)) {
    throw_input_error("--step", "a relative step in (0, 0.1]", format_number(o.relative_step));
  }
  if (!(o.jump_relative_step > 0.0 && o.jump_relative_step <= 0.1)) {
    throw_input_error("--jump-step", "a relative step in (0, 0.1]", format_number(o.jump_relative_step));
  }
  if (!(o.jump_resolution_relative > 0.0 && o.jump_resolution_relative <= 1e-2)) {
    throw_input_error("jump resolution", "a relative resolution in (0, 0.01]", format_number(o.jump_resolution_relative));
  }
  SensitivityResult out;
  out.case_run = sensitivity_case(input, o);
  const Case& c = out.case_run;
  check_case(c);
  const std::vector<std::string> keys = o.keys.empty() ? default_sensitivity_keys(c) : o.keys;
  if (keys.empty()) throw_input_error("--keys", "at least one numeric key with a nonzero value", "none");
  std::vector<double> x(keys.size()), h(keys.size()), hj(keys.size(), 0.0);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    x[i] = number_value(c, keys[i]);
    if (x[i] == 0.0) throw_input_error("--keys " + keys[i], "a key with a nonzero value (the step is relative to it)", "0");
    h[i] = step_for(c, keys[i], x[i], o.relative_step);
  }

  Nominal n;
  n.run = simulate_case(c);
  n.criteria = criteria_by_name(n.run.criteria);
  ++out.simulations;
  bool jump = o.jump_speed;
  if (o.criteria.empty()) {
    for (const auto& [name, v] : n.criteria) {
      if (starts_with(name, "jump.") || name.find("_cam_angle_deg.") != std::string::npos) continue;
      out.criteria.push_back(name);
    }
  } else {
    for (const std::string& name : o.criteria) {
      if (name == kJumpOnsetCriterion) {
        jump = true;
        continue;
      }
      criterion_value(n.criteria, name);  // throws, naming the criteria there are
      out.criteria.push_back(name);
    }
  }
  JumpOnset onset;
  if (jump) {
    onset = find_jump_onset(c, 1.0);  // the bracket, then refined below
    out.simulations += onset.simulations;
    if (onset.found) {
      Case start = c;
      start.model.speed_rpm = 0.95 * onset.onset_rpm;
      onset = find_jump_onset(start, o.jump_resolution_relative * onset.onset_rpm);
      out.simulations += onset.simulations;
    }
    if (onset.found) {
      out.jump_onset_rpm = onset.onset_rpm;
      out.criteria.push_back(kJumpOnsetCriterion);
    } else {
      out.skipped.emplace_back(kJumpOnsetCriterion, "no jump below 100000 rpm");
    }
  }
  for (const std::string& name : out.criteria) {
    n.field.push_back(name == kJumpOnsetCriterion ? nullptr : extremum_field(name));
    n.index.push_back(n.field.back() ? argmax_index(n.run, n.field.back(), n.criteria.at(name)) : std::nullopt);
  }
  const bool with_onset = out.jump_onset_rpm.has_value();
  const double resolution = with_onset ? o.jump_resolution_relative * *out.jump_onset_rpm : 0.0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    // The onset is found by bisection on speed_rpm, which it does not depend on.
    if (with_onset && keys[i] != "speed_rpm") hj[i] = step_for(c, keys[i], x[i], o.jump_relative_step);
  }

  // Every perturbed run (and onset search) is an index of its own slot.
  const std::size_t per_key = 4;
  const std::size_t runs = keys.size() * per_key;
  std::vector<Reading> readings(runs);
  std::vector<double> onsets(runs, 0.0);
  std::vector<std::size_t> onset_sims(runs, 0);
  std::vector<std::size_t> tasks;
  for (std::size_t t = 0; t < runs; ++t) tasks.push_back(t);
  if (with_onset) {
    for (std::size_t t = 0; t < runs; ++t) {
      if (hj[t / per_key] > 0.0) tasks.push_back(runs + t);
    }
  }
  // Onset searches first: they are the long tasks.
  std::stable_partition(tasks.begin(), tasks.end(), [&](std::size_t t) { return t >= runs; });
  parallel_for(
      tasks.size(), o.threads,
      [&](std::size_t slot) {
        const std::size_t t = tasks[slot];
        const bool is_onset = t >= runs;
        const std::size_t r = is_onset ? t - runs : t;
        const std::size_t k = r / per_key;
        const double v = x[k] + kOffsets[r % per_key] * (is_onset ? hj[k] : h[k]);
        const Case p = with_value(c, keys[k], v);
        if (is_onset) {
          Case start = p;
          start.model.speed_rpm = 0.95 * *out.jump_onset_rpm;
          const JumpOnset j = find_jump_onset(start, resolution);
          if (!j.found) {
            throw_input_error("--keys " + keys[k] + "=" + format_number(v), "a case that jumps below 100000 rpm",
                              "no jump found");
          }
          onsets[r] = j.onset_rpm;
          onset_sims[r] = j.simulations;
        } else {
          readings[r] = read_run(simulate_case(p), n, out.criteria);
        }
      },
      o.progress);
  out.simulations += runs;
  for (std::size_t s : onset_sims) out.simulations += s;

  for (std::size_t k = 0; k < keys.size(); ++k) {
    KeySensitivity ks;
    ks.key = keys[k], ks.value = x[k], ks.step = h[k], ks.jump_step = hj[k];
    for (std::size_t q = 0; q < out.criteria.size(); ++q) {
      const std::string& name = out.criteria[q];
      CriterionDerivative d;
      d.criterion = name;
      const bool is_onset = name == kJumpOnsetCriterion;
      if (is_onset && hj[k] == 0.0) continue;  // speed_rpm: the onset does not depend on it
      const double step = is_onset ? hj[k] : h[k];
      auto f = [&](std::size_t p) { return is_onset ? onsets[k * per_key + p] : readings[k * per_key + p].value[q]; };
      // The steps as the doubles the runs were given.
      const double w1 = (x[k] + step) - (x[k] - step), w2 = (x[k] + 0.5 * step) - (x[k] - 0.5 * step);
      d.value = is_onset ? *out.jump_onset_rpm : n.criteria.at(name);
      d.coarse = (f(0) - f(1)) / w1;
      d.fine = (f(2) - f(3)) / w2;
      d.derivative = d.fine + (d.fine - d.coarse) / 3.0;
      d.error = std::abs(d.fine - d.coarse) / 3.0;
      // Each onset is known to the resolution: the fine difference's share.
      if (is_onset) d.error += 2.0 * resolution / w2;
      d.elasticity = d.value != 0.0 ? x[k] / d.value * d.derivative : 0.0;
      if (!is_onset && n.index[q]) {
        d.fixed_argmax = true;
        d.argmax_cam_angle_deg = cam_angle_deg(n.run.cycle[*n.index[q]]);
        for (std::size_t p = 0; p < per_key; ++p) {
          const std::optional<double>& m = readings[k * per_key + p].moved_to_deg[q];
          if (m) d.argmax_moved = true, d.moved_to_deg.push_back(*m);
        }
        if (d.argmax_moved) {
          // The grid extremum itself (what a sweep differences) then steps
          // from one sample to another: its slope differs from the one at
          // fixed argmax by the step, and the error says so.
          auto g = [&](std::size_t p) { return readings[k * per_key + p].own[q]; };
          const double c1 = (g(0) - g(1)) / w1, c2 = (g(2) - g(3)) / w2;
          d.grid_derivative = c2;
          d.error = std::max({d.error, std::abs(c1 - d.derivative), std::abs(c2 - d.derivative)});
        } else {
          d.grid_derivative = d.derivative;
        }
      }
      ks.criteria.push_back(d);
    }
    out.keys.push_back(ks);
  }
  return out;
}

namespace {

struct Row {
  const KeySensitivity* key;
  const CriterionDerivative* d;
};

// Per criterion, its rows sorted by |elasticity|, largest first (ties by
// key order).
std::vector<Row> rows_of(const SensitivityResult& r, const std::string& criterion) {
  std::vector<Row> rows;
  for (const KeySensitivity& k : r.keys) {
    for (const CriterionDerivative& d : k.criteria) {
      if (d.criterion == criterion) rows.push_back({&k, &d});
    }
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return std::abs(a.d->elasticity) > std::abs(b.d->elasticity); });
  return rows;
}

}  // namespace

nlohmann::json sensitivity_to_json(const SensitivityResult& r) {
  const SolverSettings& s = r.case_run.solver;
  nlohmann::json j{{"solver", {{"method", to_string(s.method)}, {"rtol", s.rtol}, {"atol", s.atol}}},
                   {"simulations", r.simulations},
                   {"keys", nlohmann::json::array()},
                   {"criteria", nlohmann::json::object()},
                   {"skipped", nlohmann::json::array()}};
  for (const KeySensitivity& k : r.keys) {
    nlohmann::json e{{"key", k.key}, {"value", k.value}, {"step", k.step}};
    if (k.jump_step > 0.0) e["jump_step"] = k.jump_step;
    j["keys"].push_back(e);
  }
  for (const std::string& name : r.criteria) {
    nlohmann::json rows = nlohmann::json::array();
    double value = 0.0;
    for (const Row& row : rows_of(r, name)) {
      const CriterionDerivative& d = *row.d;
      value = d.value;
      nlohmann::json e{{"key", row.key->key},       {"key_value", row.key->value}, {"derivative", d.derivative},
                       {"error", d.error},          {"elasticity", d.elasticity},  {"derivative_h", d.coarse},
                       {"derivative_h_half", d.fine}, {"fixed_argmax", d.fixed_argmax}};
      if (d.fixed_argmax) {
        e["argmax_cam_angle_deg"] = d.argmax_cam_angle_deg;
        e["argmax_moved"] = d.argmax_moved;
        if (d.argmax_moved) e["argmax_moved_to_deg"] = d.moved_to_deg, e["grid_extremum_derivative"] = d.grid_derivative;
      }
      rows.push_back(e);
    }
    j["criteria"][name] = {{"value", value}, {"keys", rows}};
  }
  for (const auto& [k, why] : r.skipped) j["skipped"].push_back({{"name", k}, {"reason", why}});
  if (r.jump_onset_rpm) j["jump_onset_rpm"] = *r.jump_onset_rpm;
  return j;
}

std::string sensitivity_table(const SensitivityResult& r) {
  std::string out = printf_string("solver %s rtol %s atol %s, %zu simulations\n", to_string(r.case_run.solver.method).c_str(),
                         format_number(r.case_run.solver.rtol).c_str(), format_number(r.case_run.solver.atol).c_str(),
                         r.simulations);
  for (const std::string& name : r.criteria) {
    const std::vector<Row> rows = rows_of(r, name);
    if (rows.empty()) continue;
    out += printf_string("\n%s = %.6g\n", name.c_str(), rows.front().d->value);
    out += printf_string("  %-42s %12s %13s %10s %11s  %s\n", "key", "value", "derivative", "+- error", "elasticity", "note");
    for (const Row& row : rows) {
      const CriterionDerivative& d = *row.d;
      std::string note;
      if (d.argmax_moved) {
        note = printf_string("argmax moves from %.2f deg to", d.argmax_cam_angle_deg);
        // The perturbed runs' angles as printed, each once (two runs often land on one sample).
        std::vector<std::string> seen;
        for (double a : d.moved_to_deg) {
          const std::string at = printf_string(" %.2f", a);
          if (std::find(seen.begin(), seen.end(), at) == seen.end()) seen.push_back(at), note += at;
        }
      }
      out += printf_string("  %-42s %12.5g %13.5g %10.2g %11.4g  %s\n", row.key->key.c_str(), row.key->value, d.derivative,
                  d.error, d.elasticity, note.c_str());
    }
  }
  for (const auto& [k, why] : r.skipped) out += printf_string("\nskipped %s: %s\n", k.c_str(), why.c_str());
  return out;
}

}  // namespace coscad
