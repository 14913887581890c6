#include "engine/case_keys.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "reference/input_error.h"
#include "reference/motion/motion_law.h"

namespace coscad {
namespace {

enum class Type { number, integer, boolean, text, number_list };

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
};

struct KeyDef {
  std::string key;
  Type type;
  std::string unit;
  Range range;
  std::vector<std::string> choices;
  std::string symbol;
  std::function<void(Case&, const CaseValue&)> set;
  std::function<CaseValue(const Case&)> get;
};

std::string describe(Type type, const std::string& unit, const Range& r,
                     const std::vector<std::string>& choices) {
  switch (type) {
    case Type::number:
    case Type::integer: {
      std::string s = type == Type::number ? "a number in " : "an integer in ";
      s += (r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) +
           (r.hi_open ? ")" : "]");
      if (!unit.empty()) s += " " + unit;
      return s;
    }
    case Type::boolean: return "true or false";
    case Type::text: {
      if (choices.empty()) return "a text (" + unit + ")";
      std::string s = "one of";
      for (const std::string& c : choices) s += " " + c;
      return s;
    }
    case Type::number_list: return "an array of finite numbers" + (unit.empty() ? "" : " " + unit);
  }
  return "";
}

std::string show(const CaseValue& v) {
  struct Visitor {
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "'" + s + "'"; }
    std::string operator()(const std::vector<double>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + format_number(l[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string type_name(const CaseValue& v) {
  switch (v.index()) {
    case 0: return "the number ";
    case 1: return "the boolean ";
    case 2: return "the text ";
    default: return "the array ";
  }
}

// Checks `value` against the definition and returns it converted.
CaseValue checked(const std::string& where, Type type, const std::string& unit, const Range& r,
                  const std::vector<std::string>& choices, const CaseValue& value) {
  const std::string expected = describe(type, unit, r, choices);
  auto fail = [&](const std::string& got) { throw_input_error(where, expected, got); };
  switch (type) {
    case Type::number:
    case Type::integer: {
      if (!std::holds_alternative<double>(value)) fail(type_name(value) + show(value));
      const double x = std::get<double>(value);
      const bool in = std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) &&
                      (r.hi_open ? x < r.hi : x <= r.hi);
      if (!in || (type == Type::integer && x != std::floor(x))) fail(format_number(x));
      return x;
    }
    case Type::boolean:
      if (!std::holds_alternative<bool>(value)) fail(type_name(value) + show(value));
      return value;
    case Type::text: {
      if (!std::holds_alternative<std::string>(value)) fail(type_name(value) + show(value));
      const std::string& s = std::get<std::string>(value);
      if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) fail(show(value));
      return value;
    }
    case Type::number_list: {
      if (!std::holds_alternative<std::vector<double>>(value)) fail(type_name(value) + show(value));
      for (double x : std::get<std::vector<double>>(value)) {
        if (!std::isfinite(x)) fail(show(value));
      }
      return value;
    }
  }
  return value;
}

using Ref = std::function<double&(Case&)>;

KeyDef number(std::string key, std::string unit, Range range, std::string symbol, Ref ref) {
  KeyDef d{std::move(key), Type::number, std::move(unit), range, {}, std::move(symbol), {}, {}};
  d.set = [ref](Case& c, const CaseValue& v) { ref(c) = std::get<double>(v); };
  d.get = [ref](const Case& c) -> CaseValue { return ref(const_cast<Case&>(c)); };
  return d;
}

constexpr Range positive(double hi) { return {0.0, hi, true, false}; }
constexpr Range non_negative(double hi) { return {0.0, hi, false, false}; }

// The laws, and for a program or a segment "table" (a lift table); the
// reference motion of the lift error is "program" or a law.
std::vector<std::string> motion_choices(bool reference) {
  std::vector<std::string> v;
  if (reference) v.push_back("program");
  for (std::string_view n : motion_law_names()) v.emplace_back(n);
  if (!reference) v.push_back("table");
  return v;
}

// An optional number: set, or unset with what the default is in words.
KeyDef optional_number(std::string key, std::string unit, Range range, std::string symbol,
                       std::function<std::optional<double>&(Case&)> ref, std::string unset) {
  KeyDef d{std::move(key), Type::number, std::move(unit), range, {}, std::move(symbol), {}, {}};
  d.set = [ref](Case& c, const CaseValue& v) { ref(c) = std::get<double>(v); };
  d.get = [ref, unset](const Case& c) -> CaseValue {
    const std::optional<double>& o = ref(const_cast<Case&>(c));
    return o ? CaseValue(*o) : CaseValue(unset);
  };
  return d;
}

const std::vector<KeyDef>& registry() {
  static const std::vector<KeyDef> keys = [] {
    std::vector<KeyDef> k;
    k.push_back(number("speed_rpm", "rpm", positive(1e5), "omega", [](Case& c) -> double& {
      return c.model.speed_rpm;
    }));
    {
      KeyDef d{"cycles", Type::integer, "", {1, 1000, false, false}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.cycles = static_cast<int>(std::get<double>(v)); };
      d.get = [](const Case& c) -> CaseValue { return static_cast<double>(c.cycles); };
      k.push_back(d);
    }
    {
      KeyDef d{"program.motion", Type::text, "", {}, motion_choices(false), "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.model.program.motion = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.model.program.motion; };
      k.push_back(d);
    }
    k.push_back(number("program.lift_m", "m", positive(1.0), "total rise",
                       [](Case& c) -> double& { return c.model.program.lift_m; }));
    {
      KeyDef d{"program.polynomial_coefficients", Type::number_list, "(c0, c1, ... of s(u) = sum c_k u^k)",
               {}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model.program.polynomial_coefficients = std::get<std::vector<double>>(v);
      };
      d.get = [](const Case& c) -> CaseValue { return c.model.program.polynomial_coefficients; };
      k.push_back(d);
    }
    {
      KeyDef d{"program.table_file", Type::text,
               "path of a lift table CSV, columns cam_angle_deg and lift_m or lift_mm, for program.motion = table; relative to the case file",
               {}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model.program.table_file = std::get<std::string>(v);
        c.model.program.table.reset();
      };
      d.get = [](const Case& c) -> CaseValue { return c.model.program.table_file; };
      k.push_back(d);
    }
    k.push_back(optional_number("program.table_smoothing", "(dimensionless chi-square bound of the table fit)",
                                {0.0, 1e9, false, false}, "SM",
                                [](Case& c) -> std::optional<double>& { return c.model.program.table_smoothing; },
                                "the number of table rows N for a periodic fit, 4 N for a stroke fitted from rest to rest"));
    k.push_back(optional_number("program.table_rounding_m", "m (the rounding of the tabulated lifts)",
                                {0.0, 0.01, true, false}, "",
                                [](Case& c) -> std::optional<double>& { return c.model.program.table_rounding_m; },
                                "read off the decimals of the table"));
    k.push_back(number("cam.base_circle_diameter_m", "m", positive(10.0), "2 R_b",
                       [](Case& c) -> double& { return c.model.cam.base_circle_diameter_m; }));
    k.push_back(number("cam.roller_diameter_m", "m", positive(10.0), "2 R_r",
                       [](Case& c) -> double& { return c.model.cam.roller_diameter_m; }));
    k.push_back(number("cam.thickness_m", "m", positive(1.0), "l",
                       [](Case& c) -> double& { return c.model.cam.thickness_m; }));
    k.push_back(number("cam.offset_m", "m", {-10.0, 10.0, false, false}, "e",
                       [](Case& c) -> double& { return c.model.cam.offset_m; }));
    // Cam geometry checks (issue 16).
    k.push_back(number("cam.pressure_angle_limit_deg", "deg", {0.0, 90.0, true, false}, "",
                       [](Case& c) -> double& { return c.model.cam.pressure_angle_limit_deg; }));
    k.push_back(number("cam.density_kg_per_m3", "kg/m^3", positive(1e5), "rho",
                       [](Case& c) -> double& { return c.model.cam.density_kg_per_m3; }));
    k.push_back(number("cam.contact_eta_m2_per_N", "m^2/N", positive(1e-6), "eta",
                       [](Case& c) -> double& { return c.model.cam.contact_eta_m2_per_N; }));
    k.push_back(number("cam.contact_radius_cap_m", "m", positive(1e6), "large R2 of (4.9)",
                       [](Case& c) -> double& { return c.model.cam.contact_radius_cap_m; }));
    k.push_back(number("camshaft.mass_kg", "kg", positive(1e4), "M_cs",
                       [](Case& c) -> double& { return c.model.camshaft.mass_kg; }));
    k.push_back(number("camshaft.inertia_kg_m2", "kg m^2", positive(1e3), "I_cs",
                       [](Case& c) -> double& { return c.model.camshaft.inertia_kg_m2; }));
    k.push_back(number("camshaft.transverse_stiffness_N_per_m", "N/m", positive(1e13), "K_vs",
                       [](Case& c) -> double& { return c.model.camshaft.transverse_stiffness_N_per_m; }));
    k.push_back(number("camshaft.transverse_damping_N_s_per_m", "N s/m", non_negative(1e9), "C_vs",
                       [](Case& c) -> double& { return c.model.camshaft.transverse_damping_N_s_per_m; }));
    k.push_back(number("camshaft.torsional_stiffness_N_m_per_rad", "N m/rad", positive(1e10), "K_sf",
                       [](Case& c) -> double& { return c.model.camshaft.torsional_stiffness_N_m_per_rad; }));
    k.push_back(number("camshaft.torsional_damping_N_m_s_per_rad", "N m s/rad", non_negative(1e6), "C_sf",
                       [](Case& c) -> double& { return c.model.camshaft.torsional_damping_N_m_s_per_rad; }));
    k.push_back(number("camshaft.bearing_damping_N_m_s_per_rad", "N m s/rad", non_negative(1e6), "C_b",
                       [](Case& c) -> double& { return c.model.camshaft.bearing_damping_N_m_s_per_rad; }));
    k.push_back(number("follower.roller_mass_kg", "kg", positive(1e3), "M_r",
                       [](Case& c) -> double& { return c.model.follower.roller_mass_kg; }));
    k.push_back(number("follower.mass_kg", "kg", positive(1e3), "M_f",
                       [](Case& c) -> double& { return c.model.follower.mass_kg; }));
    k.push_back(number("follower.stiffness_N_per_m", "N/m", positive(1e13), "K_f",
                       [](Case& c) -> double& { return c.model.follower.stiffness_N_per_m; }));
    k.push_back(number("follower.damping_ratio", "(dimensionless)", non_negative(10.0), "zeta_f",
                       [](Case& c) -> double& { return c.model.follower.damping_ratio; }));
    k.push_back(number("follower.guide_a_m", "m", non_negative(10.0), "A",
                       [](Case& c) -> double& { return c.model.follower.guide_a_m; }));
    k.push_back(number("follower.guide_b_m", "m", positive(10.0), "B",
                       [](Case& c) -> double& { return c.model.follower.guide_b_m; }));
    k.push_back(number("follower.friction_coefficient", "(dimensionless)", non_negative(2.0), "C_cb",
                       [](Case& c) -> double& { return c.model.follower.friction_coefficient; }));
    k.push_back(number("follower.work_load_N", "N (positive opposes the lift)", {-1e6, 1e6, false, false}, "F_w",
                       [](Case& c) -> double& { return c.model.follower.work_load_N; }));
    {
      KeyDef d{"follower.work_load_file", Type::text,
               "path of a work-load CSV, columns cam_angle_deg and work_load_N, added to F_w; relative to the case file",
               {}, {}, "F_w(theta)", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model.follower.work_load_file = std::get<std::string>(v);
        c.model.follower.work_load_table_deg.clear();
        c.model.follower.work_load_table_N.clear();
      };
      d.get = [](const Case& c) -> CaseValue { return c.model.follower.work_load_file; };
      k.push_back(d);
    }
    k.push_back(number("spring.stiffness_N_per_m", "N/m", positive(1e10), "K_rs",
                       [](Case& c) -> double& { return c.model.spring.stiffness_N_per_m; }));
    k.push_back(number("spring.mass_kg", "kg", positive(1e3), "M_rs",
                       [](Case& c) -> double& { return c.model.spring.mass_kg; }));
    k.push_back(number("spring.damping_ratio", "(dimensionless)", non_negative(10.0), "zeta_rs",
                       [](Case& c) -> double& { return c.model.spring.damping_ratio; }));
    k.push_back(number("spring.initial_compression_m", "m", non_negative(10.0), "delta_rs",
                       [](Case& c) -> double& { return c.model.spring.initial_compression_m; }));
    {
      KeyDef d{"spring.surge", Type::boolean, "", {}, {}, "IRS (false: IRS = 0)", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.model.spring.surge = std::get<bool>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.model.spring.surge; };
      k.push_back(d);
    }
    k.push_back(number("spring.irs0_lumped_mass_fraction", "(dimensionless)", non_negative(1.0),
                       "share of M_rs on the follower when spring.surge = false",
                       [](Case& c) -> double& { return c.model.spring.irs0_lumped_mass_fraction; }));
    {
      KeyDef d{"spring.damping_split", Type::text, "", {}, {"stiffness_proportional", "uniform"}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model.spring.damping_split = std::get<std::string>(v) == "uniform"
                                           ? SpringDampingSplit::uniform
                                           : SpringDampingSplit::stiffness_proportional;
      };
      d.get = [](const Case& c) -> CaseValue {
        return std::string(c.model.spring.damping_split == SpringDampingSplit::uniform
                               ? "uniform" : "stiffness_proportional");
      };
      k.push_back(d);
    }
    {
      KeyDef d{"analysis", Type::text, "", {}, {"dynamic", "kinematic"}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.analysis = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.analysis; };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.mode", Type::text, "", {}, {"none", "simulated", "inspection", "inspection_sampled"},
               "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.lift_error.mode = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.lift_error.mode; };
      k.push_back(d);
    }
    k.push_back(number("lift_error.size_tolerance_m", "m", non_negative(0.01), "size tolerance",
                       [](Case& c) -> double& { return c.lift_error.spec.size_tolerance_m; }));
    k.push_back(number("lift_error.waviness_sd_m", "m", positive(0.001), "waviness SD, rise and return",
                       [](Case& c) -> double& { return c.lift_error.spec.waviness_sd_m; }));
    k.push_back(number("lift_error.waviness_sd_dwell_m", "m", positive(0.001), "waviness SD, dwells",
                       [](Case& c) -> double& { return c.lift_error.spec.waviness_sd_dwell_m; }));
    k.push_back(number("lift_error.interval_deg", "deg", positive(30.0), "cam angle interval",
                       [](Case& c) -> double& { return c.lift_error.spec.interval_deg; }));
    {
      KeyDef d{"lift_error.smoothing", Type::number, "(dimensionless; default 35 simulated, 0 inspection)",
               {0.0, 1e9, false, false}, {}, "SM", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.lift_error.smoothing = std::get<double>(v); };
      d.get = [](const Case& c) -> CaseValue { return effective_smoothing(c.lift_error); };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.seed", Type::integer, "", {0.0, 9007199254740992.0, false, false}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.lift_error.spec.seed = static_cast<std::uint64_t>(std::get<double>(v));
      };
      d.get = [](const Case& c) -> CaseValue { return static_cast<double>(c.lift_error.spec.seed); };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.generator", Type::text, "", {}, {"mt19937_64", "twelve_uniform"}, "RANDU + (A.9)", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.lift_error.spec.generator = std::get<std::string>(v) == "twelve_uniform" ? NormalGenerator::twelve_uniform
                                                                                   : NormalGenerator::mt19937_64;
      };
      d.get = [](const Case& c) -> CaseValue {
        return std::string(c.lift_error.spec.generator == NormalGenerator::twelve_uniform ? "twelve_uniform"
                                                                                           : "mt19937_64");
      };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.file", Type::text, "path of an inspection CSV; relative to the case file", {}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.lift_error.file = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.lift_error.file; };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.column", Type::integer, "(error column of the file, mode inspection)",
               {1, 1000, false, false}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.lift_error.column = static_cast<int>(std::get<double>(v)); };
      d.get = [](const Case& c) -> CaseValue { return static_cast<double>(c.lift_error.column); };
      k.push_back(d);
    }
    {
      KeyDef d{"lift_error.reference_motion", Type::text, "", {}, motion_choices(true), "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.lift_error.reference_motion = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.lift_error.reference_motion; };
      k.push_back(d);
    }
    {
      KeyDef d{"solver.method", Type::text, "", {}, {"rk4", "rk45", "cvode", "dop853"}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.solver.method = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.solver.method; };
      k.push_back(d);
    }
    k.push_back(number("solver.step_deg", "deg", positive(10.0), "RK4 step",
                       [](Case& c) -> double& { return c.solver.step_deg; }));
    k.push_back(number("solver.output_step_deg", "deg", positive(10.0), "output grid",
                       [](Case& c) -> double& { return c.solver.output_step_deg; }));
    k.push_back(number("solver.rtol", "(relative, rk45, dop853 and cvode)", {0.0, 0.1, true, false}, "",
                       [](Case& c) -> double& { return c.solver.rtol; }));
    k.push_back(number("solver.atol", "(absolute, every state in SI, rk45, dop853 and cvode)", {0.0, 1.0, true, false}, "",
                       [](Case& c) -> double& { return c.solver.atol; }));
    k.push_back(number("solver.rk45_beta", "(dimensionless; rk45 step-size controller: 0.04 DOPRI5's PI, 0 the I controller of scipy and ode45)",
                       {0.0, 0.2, false, false}, "",
                       [](Case& c) -> double& { return c.solver.rk45_beta; }));
    {
      KeyDef d{"solver.cvode_method", Type::text, "", {}, {"bdf", "adams"}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.solver.cvode_method = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.solver.cvode_method; };
      k.push_back(d);
    }
    return k;
  }();
  return keys;
}

const KeyDef* find_key(const std::string& key) {
  for (const KeyDef& d : registry()) {
    if (d.key == key) return &d;
  }
  return nullptr;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

[[noreturn]] void unknown_key(const std::string& source, const std::string& key) {
  std::size_t best = 4;  // suggest only keys within three edits
  std::string suggestion;
  for (const KeyDef& d : registry()) {
    const std::size_t dist = edit_distance(key, d.key);
    if (dist < best) best = dist, suggestion = d.key;
  }
  const std::string expected =
      suggestion.empty() ? "a known case key (README, \"Case keys\")" : "a known case key (did you mean " + suggestion + "?)";
  throw_input_error(source + ": " + key, expected, "an unknown key");
}

struct SegmentField {
  std::string name;
  Type type;
  std::string unit;
  Range range;
  std::vector<std::string> choices;
  std::string default_value;
};

const std::vector<SegmentField>& segment_fields() {
  static const std::vector<SegmentField> f = {
      {"kind", Type::text, "", {}, {"dwell", "rise", "return"}, "none (required)"},
      {"end_deg", Type::number, "deg", {0.0, 360.0, true, false}, {}, "none (required)"},
      {"motion", Type::text, "", {}, motion_choices(false), "program.motion"},
      {"lift_m", Type::number, "m", positive(1.0), {}, "program.lift_m"},
      {"polynomial_coefficients", Type::number_list, "(c0, c1, ... of this segment's user_polynomial)", {}, {},
       "program.polynomial_coefficients"},
      {"table_file", Type::text, "path of this segment's lift table CSV, motion = table; relative to the case file", {}, {},
       "none"},
      {"table_smoothing", Type::number, "(dimensionless)", {0.0, 1e9, false, false}, {}, "program.table_smoothing"},
      {"work_load_N", Type::number, "N (positive opposes the lift)", {-1e6, 1e6, false, false}, {}, "follower.work_load_N"},
  };
  return f;
}

std::optional<double> parse_number(std::string_view text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return x;
}

CaseValue parse_raw(Type type, const std::string& raw) {
  switch (type) {
    case Type::number:
    case Type::integer: {
      if (auto x = parse_number(raw)) return *x;
      return raw;  // reported as "the text '...'" by the type check
    }
    case Type::boolean:
      if (raw == "true") return true;
      if (raw == "false") return false;
      return raw;
    case Type::text: return raw;
    case Type::number_list: {
      // 0,0,10 or the TOML array [0, 0, 10] (spaces allowed around numbers).
      std::string text = raw;
      const auto b = text.find_first_not_of(" \t");
      const auto e = text.find_last_not_of(" \t");
      if (b != std::string::npos && text[b] == '[' && text[e] == ']') text = text.substr(b + 1, e - b - 1);
      std::vector<double> values;
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        std::string_view item = std::string_view(text).substr(start, comma - start);
        while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
        while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
        auto x = parse_number(item);
        if (!x) return raw;
        values.push_back(*x);
        start = comma + 1;
      }
      return values;
    }
  }
  return raw;
}

}  // namespace

bool is_case_table(const std::string& prefix) {
  for (const KeyDef& d : registry()) {
    if (d.key.size() > prefix.size() && d.key.compare(0, prefix.size(), prefix) == 0 && d.key[prefix.size()] == '.') {
      return true;
    }
  }
  return prefix == "program";  // program.segment tables
}

// A default as a case file spells it: numbers in full precision, text
// quoted, an empty text or list as what it means.
std::string default_text(const KeyDef& d) {
  const CaseValue v = d.get(Case{});
  if (const auto* s = std::get_if<std::string>(&v); s && s->empty()) return "none";
  if (const auto* s = std::get_if<std::string>(&v); s && d.type != Type::text) return *s;  // an unset optional number
  if (const auto* l = std::get_if<std::vector<double>>(&v); l && l->empty()) return "none";
  return show(v);
}

std::vector<CaseKeyInfo> case_key_info() {
  std::vector<CaseKeyInfo> v;
  for (const KeyDef& d : registry()) {
    v.push_back({d.key, describe(d.type, d.unit, d.range, d.choices), d.symbol, default_text(d)});
  }
  return v;
}

bool is_integer_key(const std::string& key) {
  const KeyDef* d = find_key(key);
  return d && d->type == Type::integer;
}

std::vector<CaseKeyInfo> segment_key_info() {
  std::vector<CaseKeyInfo> v;
  for (const SegmentField& f : segment_fields()) {
    v.push_back({"program.segment." + f.name, describe(f.type, f.unit, f.range, f.choices), "", f.default_value});
  }
  return v;
}

void apply_case_value(Case& c, const std::string& key, const CaseValue& value,
                      const std::string& source) {
  const KeyDef* d = find_key(key);
  if (!d) unknown_key(source, key);
  d->set(c, checked(source + ": " + key, d->type, d->unit, d->range, d->choices, value));
}

void apply_segment_value(Case& c, std::size_t index, const std::string& field,
                         const CaseValue& value, const std::string& source) {
  auto& segments = c.model.program.segments;
  const std::string where = source + ": program.segment[" + std::to_string(index + 1) + "]." + field;
  if (index > segments.size()) {
    throw_input_error(source + ": program.segment", "segment numbers 1.." + std::to_string(segments.size() + 1),
                      std::to_string(index + 1));
  }
  const SegmentField* f = nullptr;
  for (const SegmentField& s : segment_fields()) {
    if (s.name == field) f = &s;
  }
  if (!f) {
    std::string names;
    for (const SegmentField& s : segment_fields()) names += (names.empty() ? "" : ", ") + s.name;
    throw_input_error(where, "a segment field: " + names, "an unknown field");
  }
  const CaseValue v = checked(where, f->type, f->unit, f->range, f->choices, value);
  if (index == segments.size()) segments.emplace_back();
  c.model.program.segments_given = true;
  SegmentSpec& s = segments[index];
  if (field == "kind") {
    const std::string& k = std::get<std::string>(v);
    s.kind = k == "dwell" ? SegmentKind::dwell : k == "rise" ? SegmentKind::rise : SegmentKind::fall;
  } else if (field == "end_deg") {
    s.end_deg = std::get<double>(v);
  } else if (field == "motion") {
    s.motion = std::get<std::string>(v);
  } else if (field == "polynomial_coefficients") {
    s.polynomial_coefficients = std::get<std::vector<double>>(v);
  } else if (field == "table_file") {
    s.table_file = std::get<std::string>(v);
    s.table.reset();
  } else if (field == "table_smoothing") {
    s.table_smoothing = std::get<double>(v);
  } else if (field == "work_load_N") {
    s.work_load_N = std::get<double>(v);
  } else {
    s.lift_m = std::get<double>(v);
  }
}

void apply_assignment(Case& c, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw_input_error("--set", "key=value (for example speed_rpm=1900)", "'" + std::string(assignment) + "'");
  }
  const std::string key(assignment.substr(0, eq));
  const std::string raw(assignment.substr(eq + 1));
  const std::string prefix = "program.segment.";
  if (key.rfind(prefix, 0) == 0) {
    const std::string rest = key.substr(prefix.size());
    const std::size_t dot = rest.find('.');
    auto n = parse_number(std::string_view(rest).substr(0, dot));
    if (dot == std::string::npos || !n || *n < 1 || *n != std::floor(*n)) {
      throw_input_error("--set " + key, "program.segment.N.field with N = 1, 2, ...", "'" + key + "'");
    }
    const std::string field = rest.substr(dot + 1);
    Type type = Type::text;
    for (const SegmentField& f : segment_fields()) {
      if (f.name == field) type = f.type;
    }
    apply_segment_value(c, static_cast<std::size_t>(*n) - 1, field, parse_raw(type, raw), "--set");
    return;
  }
  const KeyDef* d = find_key(key);
  if (!d) unknown_key("--set", key);
  apply_case_value(c, key, parse_raw(d->type, raw), "--set");
}

double effective_smoothing(const LiftErrorCase& e) {
  if (e.smoothing) return *e.smoothing;
  return e.mode == "simulated" ? 35.0 : 0.0;  // section 5.4; section 5.3 (a)
}

void validate_case(const Case& c) {
  const double outputs = 360.0 / c.solver.output_step_deg;
  if (std::abs(outputs - std::round(outputs)) > 1e-9 * outputs) {
    throw_input_error("solver.output_step_deg", "a step in (0, 10] deg that divides 360 deg",
                      format_number(c.solver.output_step_deg));
  }
  if (c.lift_error.mode == "simulated") {
    const double n = 360.0 / c.lift_error.spec.interval_deg;
    if (std::abs(n - std::round(n)) > 1e-9 * n || n < 4) {
      throw_input_error("lift_error.interval_deg", "an interval in (0, 30] deg that divides 360 deg",
                        format_number(c.lift_error.spec.interval_deg));
    }
  }
  if ((c.lift_error.mode == "inspection" || c.lift_error.mode == "inspection_sampled") && c.lift_error.file.empty()) {
    throw_input_error("lift_error.file", "the path of an inspection CSV for mode " + c.lift_error.mode, "none");
  }
  if (c.solver.method == "rk4") {
    const double per_cycle = 360.0 / c.solver.step_deg;
    if (std::abs(per_cycle - std::round(per_cycle)) > 1e-9 * per_cycle) {
      throw_input_error("solver.step_deg", "a step in (0, 10] deg that divides 360 deg",
                        format_number(c.solver.step_deg));
    }
    const double ratio = c.solver.output_step_deg / c.solver.step_deg;
    if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1) {
      throw_input_error("solver.output_step_deg",
                        "a whole multiple of solver.step_deg = " + format_number(c.solver.step_deg) +
                            " deg for rk4 (its outputs are its steps)",
                        format_number(c.solver.output_step_deg));
    }
  }
}

std::vector<std::pair<std::string, CaseValue>> resolved_case_values(const Case& c) {
  std::vector<std::pair<std::string, CaseValue>> v;
  for (const KeyDef& d : registry()) {
    CaseValue value = d.get(c);
    // An unset optional number reads back as the text of its default rule
    // (for `coscad keys`); the echo leaves it out, so it reads back unset.
    if (std::holds_alternative<std::string>(value) && d.type != Type::text) continue;
    v.emplace_back(d.key, std::move(value));
  }
  return v;
}

}  // namespace coscad
