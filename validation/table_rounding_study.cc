#include "validation/table_rounding_study.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/montecarlo.h"
#include "engine/parallel.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/criteria.h"
#include "reference/input_error.h"
#include "reference/random_normal.h"

namespace coscad {
namespace {

// The criteria compared, by simulate's JSON names.
struct Criterion {
  const char* name;
  std::optional<double> (*get)(const Criteria&);
  bool force_or_torque;
};

const Criterion kCriteria[] = {
    {"rms_deviation_m_per_s2", [](const Criteria& c) { return std::optional<double>(c.rms_deviation_m_per_s2); },
     false},
    {"peak_deviation_m_per_s2.rise", [](const Criteria& c) { return c.peak_deviation_rise_m_per_s2; }, false},
    {"peak_deviation_m_per_s2.return", [](const Criteria& c) { return c.peak_deviation_return_m_per_s2; }, false},
    {"contact_force_N.rise_max", [](const Criteria& c) { return c.contact_force_rise_max_N; }, true},
    {"contact_force_N.rise_min", [](const Criteria& c) { return c.contact_force_rise_min_N; }, true},
    {"contact_force_N.upper_dwell_max", [](const Criteria& c) { return c.contact_force_upper_dwell_max_N; }, true},
    {"contact_force_N.return_max", [](const Criteria& c) { return c.contact_force_return_max_N; }, true},
    {"contact_force_N.return_min", [](const Criteria& c) { return c.contact_force_return_min_N; }, true},
    {"cam_torque_N_m.rise_max", [](const Criteria& c) { return c.cam_torque_rise_max_N_m; }, true},
    {"cam_torque_N_m.return_min", [](const Criteria& c) { return c.cam_torque_return_min_N_m; }, true},
};

// Nested JSON from a dotted name: "contact_force_N.rise_max" -> /contact_force_N/rise_max.
nlohmann::json::json_pointer pointer(const char* dotted) {
  std::string p = std::string("/") + dotted;
  std::replace(p.begin(), p.end(), '.', '/');
  return nlohmann::json::json_pointer(p);
}

nlohmann::json criteria_json(const Criteria& c) {
  nlohmann::json j = nlohmann::json::object();
  for (const Criterion& k : kCriteria) {
    if (const auto v = k.get(c)) j[pointer(k.name)] = *v;
  }
  return j;
}

// Below any rounding a table is written to: rows "to every digit".
constexpr double kUnroundedQuantum_m = 1e-15;
// The roundings the unrounded rows are fitted as, 10 um to 1 nm.
constexpr double kScanRoundings_m[] = {1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9};

double relative(double value, double reference) { return (value - reference) / std::abs(reference); }

// The table case: the closed-form case's program as rows, its segments
// given; the case's program.table_smoothing, if any, is the fit's SM (the
// default fit without it), its rounding the table's own.
Case table_case(const Case& closed, LiftTable table) {
  Case t = closed;
  t.model.program.motion = "table";
  t.model.program.table = std::make_shared<const LiftTable>(std::move(table));
  t.model.program.table_rounding_m.reset();
  t.files.program_table.clear();
  t.program_segments_given = true;
  return t;
}

// The run's criteria with each sample sorted by the sign of the law's
// acceleration instead of the fitted one's (the force criteria split a
// stroke by that sign, reference/criteria.h).
Criteria criteria_by_law_sign(const SimulationResult& r, const CamProgram& law) {
  std::vector<SystemSample> cycle = r.cycle;
  const double w2 = r.derived.omega_rad_per_s * r.derived.omega_rad_per_s;
  for (SystemSample& s : cycle) s.theoretical_accel_m_per_s2 = law.at(s.cam_angle_rad).d2s * w2;
  return compute_criteria(cycle, *r.program, r.derived.omega_rad_per_s);
}

// The run's criteria with each rise and return split where its fitted
// velocity is largest (sampled every 0.01 degree) instead of by the sign of
// each sample's acceleration: for the laws the same split (their
// acceleration changes sign once, at the velocity maximum), for a table
// one that a near-zero acceleration at the stroke's ends cannot flip.
Criteria criteria_split_at_velocity_maximum(const SimulationResult& r) {
  const CamProgram& p = *r.program;
  std::vector<double> split_rad(p.segments().size(), 0.0);
  for (std::size_t i = 0; i < p.segments().size(); ++i) {
    const Segment& seg = p.segments()[i];
    if (seg.kind == SegmentKind::dwell) continue;
    const int n = static_cast<int>(std::lround((seg.end_rad - seg.start_rad) * 180.0 / std::numbers::pi / 0.01));
    double best = -1.0;
    for (int k = 0; k <= n; ++k) {
      const double th = seg.start_rad + (seg.end_rad - seg.start_rad) * k / n;
      const double v = std::abs(p.at(th).ds);
      if (v > best) best = v, split_rad[i] = th;
    }
  }
  std::vector<SystemSample> cycle = r.cycle;
  for (SystemSample& s : cycle) {
    const Segment& seg = p.segments()[s.segment];
    if (seg.kind == SegmentKind::dwell) continue;
    const bool before = wrap_angle(s.cam_angle_rad) < split_rad[s.segment];
    // A rise accelerates before its velocity maximum, a return decelerates.
    s.theoretical_accel_m_per_s2 = (seg.kind == SegmentKind::rise) == before ? 1.0 : -1.0;
  }
  // Only the force criteria are read from this: the RMS and peak deviations
  // of the signs are meaningless.
  return compute_criteria(cycle, p, r.derived.omega_rad_per_s);
}

// Largest |S'' - s''| w^2 of the fitted program against the law's, over the
// first and last kEndDeg of each rise and return, and over the rest of them.
constexpr double kEndDeg = 3.0;
nlohmann::json fit_acceleration_error(const CamProgram& fit, const CamProgram& law, double omega) {
  double ends = 0.0, interior = 0.0;
  for (const Segment& seg : law.segments()) {
    if (seg.kind == SegmentKind::dwell) continue;
    const double a = seg.start_rad * 180.0 / std::numbers::pi, b = seg.end_rad * 180.0 / std::numbers::pi;
    const int n = static_cast<int>(std::lround((b - a) / 0.01));
    for (int i = 0; i <= n; ++i) {
      const double deg = a + (b - a) * i / n;
      const double th = deg * std::numbers::pi / 180.0;
      const double e = std::abs(fit.at(th).d2s - law.at(th).d2s) * omega * omega;
      double& m = (deg - a < kEndDeg || b - deg < kEndDeg) ? ends : interior;
      m = std::max(m, e);
    }
  }
  return {{"stroke_ends_max", ends}, {"interior_max", interior}, {"stroke_end_width_deg", kEndDeg}};
}

void put_differences(nlohmann::json& j, const Criteria& value, const Criteria& reference) {
  nlohmann::json rel = nlohmann::json::object();
  double worst_force = 0.0;
  for (const Criterion& k : kCriteria) {
    const auto ref = k.get(reference);
    const auto v = k.get(value);
    if (!ref || !v) continue;
    const double r = relative(*v, *ref);
    rel[pointer(k.name)] = r;
    if (k.force_or_torque) worst_force = std::max(worst_force, std::abs(r));
  }
  j["criteria"] = criteria_json(value);
  j["relative_difference"] = rel;
  j["rms_relative_difference"] = relative(value.rms_deviation_m_per_s2, reference.rms_deviation_m_per_s2);
  j["forces_torques_max_relative_difference"] = worst_force;
}

// One rounding: the unshifted table, the diagnostics, then `samples` shifted tables.
nlohmann::json rounding_json(const Case& closed, const CamProgram& law, const Criteria& reference, double q,
                             const TableRoundingOptions& o) {
  const Setup table = resolve(table_case(closed, rounded_lift_table(law, o.step_deg, q, 0.0)));
  const SimulationResult run = simulate(table);
  nlohmann::json j{{"rounding_m", q}};
  put_differences(j, run.criteria, reference);
  nlohmann::json by_sign = nlohmann::json::object();
  put_differences(by_sign, criteria_by_law_sign(run, law), reference);
  j["by_law_sign"] = by_sign;
  const Criteria split = criteria_split_at_velocity_maximum(run);
  double split_worst = 0.0;
  for (const Criterion& k : kCriteria) {
    const auto ref = k.get(reference), v = k.get(split);
    if (k.force_or_torque && ref && v) split_worst = std::max(split_worst, std::abs(relative(*v, *ref)));
  }
  j["split_at_velocity_maximum"] = {{"forces_torques_max_relative_difference", split_worst}};
  j["fit_acceleration_error_m_per_s2"] = fit_acceleration_error(*table.program, law, run.derived.omega_rad_per_s);

  // The law's rows to every digit, fitted as if rounded to q (the same dy
  // and SM): what the fit does without the rounding's noise.
  Case exact_case = table_case(closed, rounded_lift_table(law, o.step_deg, kUnroundedQuantum_m, 0.0));
  exact_case.model.program.table_rounding_m = q;
  const Setup exact = resolve(exact_case);
  const SimulationResult exact_run = simulate(exact);
  nlohmann::json unrounded = nlohmann::json::object();
  put_differences(unrounded, exact_run.criteria, reference);
  unrounded["fit_acceleration_error_m_per_s2"] =
      fit_acceleration_error(*exact.program, law, exact_run.derived.omega_rad_per_s);
  j["unrounded"] = unrounded;

  std::vector<Criteria> shifted(o.samples);
  parallel_for(o.samples, 0, [&](std::size_t k) {
    shifted[k] =
        simulate_case(table_case(closed, rounded_lift_table(law, o.step_deg, q, table_offset(q, o.seed, k)))).criteria;
  });
  nlohmann::json spread = nlohmann::json::object();
  for (const Criterion& k : kCriteria) {
    const auto ref = k.get(reference);
    std::vector<double> x;
    for (const Criteria& c : shifted) {
      if (const auto s = k.get(c)) x.push_back(*s);
    }
    if (!ref || x.empty()) continue;
    double sum = 0.0;
    for (double s : x) sum += s;  // in index order: the same bits every run
    std::sort(x.begin(), x.end());
    spread[pointer(k.name)] = {{"mean", sum / static_cast<double>(x.size())},
                               {"min", x.front()},
                               {"max", x.back()},
                               {"p2.5", percentile_sorted(x, 2.5)},
                               {"p97.5", percentile_sorted(x, 97.5)},
                               {"relative_mean", relative(sum / static_cast<double>(x.size()), *ref)},
                               {"relative_min", relative(x.front(), *ref)},
                               {"relative_max", relative(x.back(), *ref)},
                               {"tables", x.size()}};
  }
  j["spread"] = spread;
  return j;
}

}  // namespace

const std::vector<std::string>& continuous_acceleration_laws() {
  static const std::vector<std::string> laws{"cycloidal", "modified_trapezoidal", "polynomial_345",
                                             "polynomial_4567", "modified_sine"};
  return laws;
}

LiftTable rounded_lift_table(const LiftProfile& profile, double step_deg, double q_m, double offset_m) {
  LiftTable t;
  t.source = "lift tabulated every " + format_number(step_deg) + " deg, rounded to " + format_number(q_m) + " m";
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  for (int k = 0; k < n; ++k) {
    const double deg = k * step_deg;
    const double s = profile.at(deg * std::numbers::pi / 180.0).s;
    t.angle_deg.push_back(deg);
    t.lift_m.push_back(q_m * std::round((s + offset_m) / q_m) - offset_m);
    t.line.push_back(k + 2);  // as if under a header line
  }
  t.detected_rounding_m = q_m;
  return t;
}

double table_offset(double q_m, std::uint64_t seed, std::size_t k) {
  std::mt19937_64 engine(realisation_seed(seed, k));
  const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;  // [0, 1), no library distribution
  return (u - 0.5) * q_m;
}

nlohmann::json table_rounding_study(const Case& c, const TableRoundingOptions& o) {
  if (c.model.program.motion == "table") {
    throw_input_error("program.motion", "a law for study table_rounding (it tabulates each of the five laws itself)",
                      "'table'");
  }
  nlohmann::json laws = nlohmann::json::object();
  for (const std::string& law : o.laws) {
    Case closed = c;
    apply_assignment(closed, "program.motion=" + law);
    const Setup setup = resolve(closed);
    const Criteria reference = simulate(setup).criteria;
    const CamProgram& program = *setup.program;
    // The fit's own part against the rounding it is told: unrounded rows
    // fitted with the dy of each q.
    nlohmann::json scan = nlohmann::json::array();
    for (double q : kScanRoundings_m) {
      Case exact = table_case(closed, rounded_lift_table(program, o.step_deg, kUnroundedQuantum_m, 0.0));
      exact.model.program.table_rounding_m = q;
      const Criteria e = simulate_case(exact).criteria;
      scan.push_back({{"rounding_m", q},
                      {"rms_deviation_m_per_s2", e.rms_deviation_m_per_s2},
                      {"rms_relative_difference", relative(e.rms_deviation_m_per_s2, reference.rms_deviation_m_per_s2)}});
    }
    laws[law] = {{"closed_form", criteria_json(reference)},
                 {"unrounded_fitted_as", scan},
                 {"fine", rounding_json(closed, program, reference, o.fine_rounding_m, o)},
                 {"coarse", rounding_json(closed, program, reference, o.coarse_rounding_m, o)}};
  }
  return {{"step_deg", o.step_deg},
          {"samples", o.samples},
          {"seed", o.seed},
          {"table_fit", table_spline_name(c.model.program.table_fit)},
          {"method", std::string("whole-cam table, the case's segments given, ") +
                         table_spline_name(c.model.program.table_fit) +
                         " fit at its default SM unless the case sets one; shifted tables: row = q round((s + d) / q) - "
                         "d, d uniform in [-q/2, q/2)"},
          {"laws", laws}};
}

}  // namespace coscad
