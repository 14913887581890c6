// What rounding a lift table does (docs/lift-tables.md, "Rounding"): the
// five continuous-acceleration laws of the basic data (thesis section 5.4,
// 1500 rpm, RK4 at 0.1 degree) tabulated every 0.5 degree, rounded to
// 0.1 um and 1 um, run as whole-cam tables with their segments given,
// against the closed-form runs of the same laws.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "engine/run.h"
#include "reference/cam_program.h"
#include "reference/criteria.h"
#include "reference/motion/motion_law.h"
#include "validation/table_rounding_study.h"

using namespace coscad;

namespace {
constexpr double kPi = std::numbers::pi;

// The issue's criterion: RMS deviation within 5 %, forces and torques within 1 %.
constexpr double kIssueRmsRel = 0.05;
constexpr double kIssueForceRel = 0.01;
// Measured figures are held to this (a fraction of the closed form's value):
// the runs are deterministic, so it only covers last-place differences of
// another compiler or libm, while a change of the fit or its smoothing moves
// them by whole percents (SM = 2 N instead of 4 N moves the RMS means by 1-5
// points, docs/lift-tables.md "Rounding").
constexpr double kMeasuredAtol = 0.005;

Case law_case(const std::string& law) {
  Case c;
  apply_assignment(c, "program.motion=" + law);
  return c;
}

// The law's lift every 0.5 degree rounded to the nearest multiple of q,
// written here independently of the study's tabulation.
Case table_of(const Case& closed, double q) {
  const CamProgram law(closed.model.program);
  LiftTable t;
  t.source = "test table";
  for (int k = 0; k < 720; ++k) {
    t.angle_deg.push_back(0.5 * k);
    t.lift_m.push_back(std::round(law.at(0.5 * k * kPi / 180.0).s / q) * q);
    t.line.push_back(k + 2);
  }
  t.detected_rounding_m = q;
  Case c = closed;
  c.model.program.motion = "table";
  c.model.program.table = std::make_shared<const LiftTable>(t);
  c.program_segments_given = true;
  return c;
}

double rel(std::optional<double> value, std::optional<double> reference) {
  REQUIRE(value.has_value());
  REQUIRE(reference.has_value());
  return (*value - *reference) / std::abs(*reference);
}

struct Forces {
  double rise_max, rise_min, upper_dwell_max, return_max, return_min, torque_rise_max, torque_return_min;
};
Forces force_differences(const Criteria& t, const Criteria& c) {
  return {rel(t.contact_force_rise_max_N, c.contact_force_rise_max_N),
          rel(t.contact_force_rise_min_N, c.contact_force_rise_min_N),
          rel(t.contact_force_upper_dwell_max_N, c.contact_force_upper_dwell_max_N),
          rel(t.contact_force_return_max_N, c.contact_force_return_max_N),
          rel(t.contact_force_return_min_N, c.contact_force_return_min_N),
          rel(t.cam_torque_rise_max_N_m, c.cam_torque_rise_max_N_m),
          rel(t.cam_torque_return_min_N_m, c.cam_torque_return_min_N_m)};
}
double worst(const Forces& f) {
  double m = 0.0;
  for (double x : {f.rise_max, f.rise_min, f.upper_dwell_max, f.return_max, f.return_min, f.torque_rise_max,
                   f.torque_return_min}) {
    m = std::max(m, std::abs(x));
  }
  return m;
}

// The study at 40 tables per law and rounding, seed 1, run once for the tests below.
const nlohmann::json& study() {
  static const nlohmann::json j = [] {
    TableRoundingOptions o;
    o.samples = 40;
    o.seed = 1;
    return table_rounding_study(Case{}, o);
  }();
  return j;
}

double spread_worst_force(const nlohmann::json& spread) {
  double m = 0.0;
  for (const char* group : {"contact_force_N", "cam_torque_N_m"}) {
    for (const auto& [name, s] : spread[group].items()) {
      m = std::max({m, std::abs(s["relative_min"].get<double>()), std::abs(s["relative_max"].get<double>())});
    }
  }
  return m;
}
}  // namespace

TEST_CASE("the study's five laws are the thesis laws with continuous acceleration", "[table][rounding]") {
  // Continuous: zero acceleration where the stroke meets a dwell and no
  // interior step (parabolic and simple harmonic start at a nonzero one).
  constexpr double kZeroAtol = 1e-12;  // closed forms evaluated at u = 0 and 1
  const std::vector<std::string>& five = continuous_acceleration_laws();
  const std::set<std::string> in(five.begin(), five.end());
  REQUIRE(in.size() == 5);
  for (std::string_view name : thesis_motion_names()) {
    const MotionLawPtr law = make_motion_law(name);
    const bool continuous = std::abs(law->at(0.0).a) <= kZeroAtol && std::abs(law->at(1.0).a) <= kZeroAtol &&
                            law->acceleration_steps().empty();
    INFO(name);
    CHECK(continuous == (in.count(std::string(name)) == 1));
    // 4-5-6-7 alone also starts with zero jerk: its lift stays under half
    // a rounding for the first degrees, which the "Rounding" section traces.
    if (continuous) CHECK((std::abs(law->at(0.0).j) <= kZeroAtol) == (name == "polynomial_4567"));
  }
}

TEST_CASE("a shifted rounding grid keeps every row within half a quantum of the lift", "[table][rounding]") {
  const CamProgram law(law_case("cycloidal").model.program);
  constexpr double q = 1e-6;
  std::set<double> offsets;
  for (std::size_t k = 0; k < 20; ++k) {
    const double d = table_offset(q, 1, k);
    CHECK(d >= -0.5 * q);
    CHECK(d < 0.5 * q);
    CHECK(d == table_offset(q, 1, k));  // seeded: the same table again
    offsets.insert(d);
    const LiftTable t = rounded_lift_table(law, 0.5, q, d);
    REQUIRE(t.angle_deg.size() == 720);
    constexpr double kHalfQuantumSlack = 1e-15;  // the subtraction of d, in metres
    for (std::size_t i = 0; i < t.angle_deg.size(); ++i) {
      const double s = law.at(t.angle_deg[i] * kPi / 180.0).s;
      CHECK(std::abs(t.lift_m[i] - s) <= 0.5 * q + kHalfQuantumSlack);
      const double steps = (t.lift_m[i] + d) / q;  // on the shifted grid
      CHECK(std::abs(steps - std::round(steps)) <= 1e-6);
    }
  }
  CHECK(offsets.size() == 20);
}

TEST_CASE("at 0.1 um forces and torques are within 1 % for the five laws and the RMS deviation within 5 % for two",
          "[table][rounding]") {
  struct Expect {
    const char* law;
    bool forces_within_1_pct;
    double rms_rel;  // measured (table - closed form) / closed form
  };
  // Measured on these tables (docs/lift-tables.md, "Rounding").
  const Expect expected[] = {{"cycloidal", true, -0.0029},
                             {"modified_trapezoidal", true, -0.0770},
                             {"polynomial_345", true, -0.0273},
                             {"polynomial_4567", true, 0.6797},
                             {"modified_sine", true, -0.0692}};
  for (const Expect& e : expected) {
    INFO(e.law);
    const Case closed = law_case(e.law);
    const SimulationResult a = simulate_case(closed);
    const SimulationResult b = simulate_case(table_of(closed, 1e-7));
    const double rms =
        (b.criteria.rms_deviation_m_per_s2 - a.criteria.rms_deviation_m_per_s2) / a.criteria.rms_deviation_m_per_s2;
    CHECK(std::abs(rms - e.rms_rel) <= kMeasuredAtol);
    // Within the issue's 5 % exactly where measured so.
    CHECK((std::abs(rms) <= kIssueRmsRel) == (std::abs(e.rms_rel) <= kIssueRmsRel));
    const Forces f = force_differences(b.criteria, a.criteria);
    CHECK((worst(f) <= kIssueForceRel) == e.forces_within_1_pct);
    // 4-5-6-7's fitted acceleration has the wrong sign in the first and
    // last 0.8 degree of each stroke (-6.6 m/s^2 where the law's is 0 to
    // 2.3): the criteria's flanks (split at the largest theoretical speed)
    // keep those samples where the law has them; sorted by the sign of the
    // fitted a_th instead, the rise minimum took in dwell-level forces
    // (measured -26.9 %).
    if (std::string(e.law) == "polynomial_4567") {
      std::vector<SystemSample> cycle = b.cycle;
      const CamProgram law(closed.model.program);
      const double w2 = b.derived.omega_rad_per_s * b.derived.omega_rad_per_s;
      for (SystemSample& s : cycle) s.theoretical_accel_m_per_s2 = law.at(s.cam_angle_rad).d2s * w2;
      CHECK(worst(force_differences(compute_criteria(cycle, *b.program, b.derived.omega_rad_per_s), a.criteria)) <=
            kIssueForceRel);
    }
  }
}

// One test case (one process under ctest) for the study's figures: the
// study runs once, about 3 s on two cores.
TEST_CASE("study table_rounding: its tables with the spread over equally valid ones and the fit's own part",
          "[table][rounding]") {
  SECTION("the study runs the tables it describes") {
    // Its unshifted 0.1 um table is this file's own tabulation: the same runs, the same bits.
    const nlohmann::json& j = study();
    for (const std::string& law : continuous_acceleration_laws()) {
      INFO(law);
      const Case closed = law_case(law);
      const Criteria a = simulate_case(closed).criteria;
      const Criteria b = simulate_case(table_of(closed, 1e-7)).criteria;
      const nlohmann::json& r = j["laws"][law];
      CHECK(r["closed_form"]["rms_deviation_m_per_s2"].get<double>() == a.rms_deviation_m_per_s2);
      CHECK(r["fine"]["criteria"]["rms_deviation_m_per_s2"].get<double>() == b.rms_deviation_m_per_s2);
      CHECK(r["fine"]["criteria"]["contact_force_N"]["rise_min"].get<double>() == *b.contact_force_rise_min_N);
      CHECK(r["coarse"]["spread"]["rms_deviation_m_per_s2"]["tables"].get<std::size_t>() == 40);
      // The criteria split each stroke at its velocity maximum (as the
      // study's own recomputation does): the same figures for every law.
      const double split = r["fine"]["split_at_velocity_maximum"]["forces_torques_max_relative_difference"];
      CHECK(split == r["fine"]["forces_torques_max_relative_difference"].get<double>());
      CHECK(split <= kIssueForceRel);
    }
  }

  SECTION("equally valid tables spread the criteria: the rounding's own contribution") {
    // 40 tables per law and rounding, each on a rounding grid shifted by a
    // seeded sub-quantum offset (seed 1): measured mean, least and largest
    // RMS deviation relative to the closed form's, and the worst force or
    // torque over all 40 (docs/lift-tables.md, "Rounding").
    struct Spread {
      double mean, min, max, worst_force;
    };
    struct Row {
      const char* law;
      Spread fine, coarse;  // 0.1 um, 1 um
    };
    const Row rows[] = {
        {"cycloidal", {0.0048, -0.0307, 0.0316, 0.0020}, {0.0272, -0.0005, 0.0456, 0.0032}},
        {"modified_trapezoidal", {-0.0369, -0.0965, 0.0111, 0.0045}, {-0.0418, -0.0793, 0.0107, 0.0090}},
        {"polynomial_345", {-0.0540, -0.0705, -0.0304, 0.0023}, {-0.0230, -0.0430, 0.0051, 0.0029}},
        {"polynomial_4567", {0.7690, 0.6703, 0.8530, 0.0049}, {2.5906, 2.3139, 2.8427, 0.0137}},
        {"modified_sine", {-0.0422, -0.0719, 0.0128, 0.0037}, {-0.0254, -0.0442, -0.0079, 0.0061}},
    };
    const nlohmann::json& j = study();
    for (const Row& row : rows) {
      for (const char* rounding : {"fine", "coarse"}) {
        INFO(row.law << ", " << rounding);
        const Spread& e = std::string(rounding) == "fine" ? row.fine : row.coarse;
        const nlohmann::json& s = j["laws"][row.law][rounding]["spread"];
        const nlohmann::json& rms = s["rms_deviation_m_per_s2"];
        CHECK(std::abs(rms["relative_mean"].get<double>() - e.mean) <= kMeasuredAtol);
        CHECK(std::abs(rms["relative_min"].get<double>() - e.min) <= kMeasuredAtol);
        CHECK(std::abs(rms["relative_max"].get<double>() - e.max) <= kMeasuredAtol);
        CHECK(std::abs(spread_worst_force(s) - e.worst_force) <= kMeasuredAtol);
      }
    }
    // What the figures say: forces and torques stay within 1 % on every table
    // of the four laws at both roundings, while the RMS deviation of
    // modified trapezoidal spreads over more than the issue's 5 % both ways
    // of zero at 0.1 um too (wider than 2 x 5 % less its own bias), so no
    // deterministic fit can hold every equally valid table within 5 %.
    for (const char* law : {"cycloidal", "modified_trapezoidal", "polynomial_345", "modified_sine"}) {
      for (const char* rounding : {"fine", "coarse"}) {
        CHECK(spread_worst_force(j["laws"][law][rounding]["spread"]) <= kIssueForceRel);
      }
    }
    // 4-5-6-7 at 0.1 um on every table too; at 1 um its upper-dwell maximum
    // (no split touches it) reaches 1.37 %.
    CHECK(spread_worst_force(j["laws"]["polynomial_4567"]["fine"]["spread"]) <= kIssueForceRel);
    const nlohmann::json& mt = j["laws"]["modified_trapezoidal"]["fine"]["spread"]["rms_deviation_m_per_s2"];
    CHECK(mt["relative_max"].get<double>() - mt["relative_min"].get<double>() > 2 * kIssueRmsRel);
  }

  SECTION("the fit's own part: unrounded rows fitted as if rounded to 0.1 um") {
    // The law's rows to every digit with program.table_rounding_m = 0.1 um
    // (the same dy and SM as the rounded table): the RMS deviation still
    // departs, so at 0.1 um the departure is the smoothing's, not only the
    // rounding's (measured; docs/lift-tables.md, "Rounding").
    const std::map<std::string, double> measured{{"cycloidal", -0.0043},
                                                 {"modified_trapezoidal", -0.0456},
                                                 {"polynomial_345", -0.0593},
                                                 {"polynomial_4567", 0.7113},
                                                 {"modified_sine", -0.0407}};
    const nlohmann::json& j = study();
    for (const auto& [law, value] : measured) {
      INFO(law);
      const nlohmann::json& u = j["laws"][law]["fine"]["unrounded"];
      CHECK(std::abs(u["rms_relative_difference"].get<double>() - value) <= kMeasuredAtol);
      // Told the rows are exact (fitted as 1 nm), the fit converges to the
    // law: its RMS deviation within 1 % (measured 0.0-0.4 %); and
    // 4-5-6-7's excess falls steadily with the rounding the fit is told
    // (measured +690 % at 10 um to +7 % at 10 nm).
    constexpr double kConvergedRel = 0.01;
    const nlohmann::json& scan = j["laws"][law]["unrounded_fitted_as"];
    REQUIRE(scan.size() == 8);
    CHECK(scan.back()["rounding_m"].get<double>() == 1e-9);
    CHECK(std::abs(scan.back()["rms_relative_difference"].get<double>()) <= kConvergedRel);
    if (law == "polynomial_4567") {
      for (std::size_t i = 1; i < scan.size(); ++i) {
        CHECK(scan[i]["rms_relative_difference"].get<double>() < scan[i - 1]["rms_relative_difference"].get<double>());
      }
    }
    // And its acceleration departs from the law's most in the first and
      // last 3 degrees of the strokes for the two polynomials (4x the interior).
      if (law == "polynomial_345" || law == "polynomial_4567") {
        const nlohmann::json& e = u["fit_acceleration_error_m_per_s2"];
        CHECK(e["stroke_ends_max"].get<double>() > 3.0 * e["interior_max"].get<double>());
      }
    }
  }
}

// The quintic fit (program.table_fit = quintic, docs/lift-tables.md "The
// quintic fit"): least Int S'''^2 from rest to rest at SM = 2 N. The same
// tables as above.
TEST_CASE("with the quintic fit the RMS deviation at 0.1 um is within 5 % for all five laws and the forces within 1 %",
          "[table][rounding]") {
  struct Expect {
    const char* law;
    double rms_rel;  // measured (table - closed form) / closed form, unshifted table
  };
  const Expect expected[] = {{"cycloidal", 0.0007},
                             {"modified_trapezoidal", -0.0440},
                             {"polynomial_345", 0.0000},
                             {"polynomial_4567", -0.0057},
                             {"modified_sine", -0.0327}};
  for (const Expect& e : expected) {
    INFO(e.law);
    Case closed = law_case(e.law);
    apply_assignment(closed, "program.table_fit=quintic");
    const SimulationResult a = simulate_case(closed);
    const SimulationResult b = simulate_case(table_of(closed, 1e-7));
    std::size_t rest_fits = 0;  // one per stroke, quintic at SM = 2 N
    for (const TableFitSummary& f : b.program->table_fits()) {
      if (f.periodic) continue;
      ++rest_fits;
      CHECK(f.spline == TableSpline::quintic);
      CHECK(f.smoothing == 2.0 * static_cast<double>(f.points));
    }
    CHECK(rest_fits == 2);
    const double rms =
        (b.criteria.rms_deviation_m_per_s2 - a.criteria.rms_deviation_m_per_s2) / a.criteria.rms_deviation_m_per_s2;
    CHECK(std::abs(rms - e.rms_rel) <= kMeasuredAtol);
    CHECK(std::abs(rms) <= kIssueRmsRel);
    CHECK(worst(force_differences(b.criteria, a.criteria)) <= kIssueForceRel);
  }
}

TEST_CASE("study table_rounding with the quintic fit: the spread over equally valid tables at 0.1 and 1 um",
          "[table][rounding]") {
  Case c;
  apply_assignment(c, "program.table_fit=quintic");
  TableRoundingOptions o;
  o.samples = 40;
  o.seed = 1;
  const nlohmann::json j = table_rounding_study(c, o);
  struct Expect {
    const char* law;
    const char* rounding;
    double mean, min, max;  // RMS deviation over the 40 shifted tables, relative
    double worst_force;     // largest |relative difference| of a force or torque over them
  };
  // Measured (docs/lift-tables.md, "The quintic fit").
  const Expect expected[] = {
      {"cycloidal", "fine", 0.0009, 0.0005, 0.0011, 0.0001},
      {"modified_trapezoidal", "fine", -0.039, -0.044, -0.036, 0.0043},
      {"polynomial_345", "fine", 0.0, 0.0, 0.0, 0.0},
      {"polynomial_4567", "fine", -0.0049, -0.0060, -0.0035, 0.0002},
      {"modified_sine", "fine", -0.029, -0.032, -0.028, 0.0025},
      {"cycloidal", "coarse", 0.0040, 0.0029, 0.0054, 0.0003},
      {"modified_trapezoidal", "coarse", -0.058, -0.065, -0.053, 0.0126},
      {"polynomial_345", "coarse", 0.0, 0.0, 0.0, 0.0},
      {"polynomial_4567", "coarse", -0.0056, -0.0071, -0.0027, 0.0007},
      {"modified_sine", "coarse", -0.018, -0.024, -0.013, 0.0050},
  };
  for (const Expect& e : expected) {
    INFO(e.law << " " << e.rounding);
    const nlohmann::json& s = j["laws"][e.law][e.rounding]["spread"];
    const nlohmann::json& rms = s["rms_deviation_m_per_s2"];
    CHECK(std::abs(rms["relative_mean"].get<double>() - e.mean) <= kMeasuredAtol);
    CHECK(std::abs(rms["relative_min"].get<double>() - e.min) <= kMeasuredAtol);
    CHECK(std::abs(rms["relative_max"].get<double>() - e.max) <= kMeasuredAtol);
    CHECK(std::abs(spread_worst_force(s) - e.worst_force) <= kMeasuredAtol);
    // At 0.1 um every one of the 41 tables meets the issue's 5 % and 1 %.
    if (std::string(e.rounding) == "fine") {
      CHECK(std::abs(rms["relative_min"].get<double>()) <= kIssueRmsRel);
      CHECK(std::abs(rms["relative_max"].get<double>()) <= kIssueRmsRel);
      CHECK(spread_worst_force(s) <= kIssueForceRel);
    }
  }
}

TEST_CASE("the quintic fit is for strokes from rest to rest: a whole-cam fit refuses it", "[table][rounding]") {
  Case t = table_of(law_case("cycloidal"), 1e-7);
  t.model.program.segments = {SegmentSpec(SegmentKind::rise, 180.0), SegmentSpec(SegmentKind::return_, 360.0)};
  t.model.program.table_fit = TableSpline::quintic;
  CHECK_THROWS_WITH(simulate_case(t), Catch::Contains("program.table_fit") && Catch::Contains("quintic") &&
                                          Catch::Contains("rest to rest"));
}
