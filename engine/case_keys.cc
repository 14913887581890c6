#include "engine/case_keys.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>

#include "engine/case_values.h"
#include "reference/input_error.h"
#include "solvers/cvode_integrator.h"
#include "solvers/dop853_integrator.h"
#include "solvers/rk45_integrator.h"
#include "reference/motion/motion_law.h"

namespace coscad {
namespace {

using namespace key_values;

const NameTable<ModelKind>& model_kind_names() {
  static const NameTable<ModelKind> t = {
      {ModelKind::seven_dof, "seven_dof"}, {ModelKind::one_mass, "one_mass"}, {ModelKind::two_mass, "two_mass"}};
  return t;
}


struct KeyDef {
  std::string key;
  Type type;
  std::string unit;
  Range range;
  std::vector<std::string> choices;
  std::string symbol;
  std::function<void(Case&, const CaseValue&)> set;
  std::function<CaseValue(const Case&)> get;
  // The range binds what a case file or --set gives; a Case field of this
  // key's C++ type holds only valid values (check_case skips it).
  bool any_stored_value_valid = false;
  // A text key whose empty value means unset (not one of its choices).
  bool empty_means_unset = false;
};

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

template <class E>
KeyDef choice(std::string key, const NameTable<E>& names, std::string symbol, std::function<E&(Case&)> ref) {
  KeyDef d{key, Type::text, "", {}, names_of(names), std::move(symbol), {}, {}};
  d.set = [ref, &names, key](Case& c, const CaseValue& v) { ref(c) = value_of(names, key, std::get<std::string>(v)); };
  d.get = [ref, &names](const Case& c) -> CaseValue { return name_of(names, ref(const_cast<Case&>(c))); };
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
      KeyDef d{"model.kind", Type::text,
               "the model: seven_dof, the full model of docs/model.md; one_mass or two_mass, a rigid cam at "
               "constant speed driving one follower mass, or a roller and a follower mass, through the Hertz "
               "contact (docs/model.md section 18); the JSON echo leaves out seven_dof",
               {}, names_of(model_kind_names()), "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model_kind = value_of(model_kind_names(), "model.kind", std::get<std::string>(v));
      };
      // The default is written as unset: every existing echo stays as it was.
      d.empty_means_unset = true;
      d.get = [](const Case& c) -> CaseValue {
        return c.model_kind == ModelKind::seven_dof ? std::string()
                                                    : std::string(name_of(model_kind_names(), c.model_kind));
      };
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
               "path of a lift table CSV, columns cam_angle_deg and lift_m or lift_mm, for program.motion = table; relative: in a case file to the case file's folder, in --set (or a JSON object or dict) to the current directory",
               {}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.files.program_table = std::get<std::string>(v);
        c.model.program.table.reset();
      };
      d.get = [](const Case& c) -> CaseValue { return c.files.program_table; };
      k.push_back(d);
    }
    {
      KeyDef d{"program.segments_source", Type::text,
               "where program.segment comes from: given in the case (or the default program), or found in a whole-cam "
               "lift table; the JSON echo writes it; on input it must agree with the case",
               {}, {"given", "found"}, "", {}, {}};
      d.empty_means_unset = true;
      d.set = [](Case& c, const CaseValue& v) { c.program_segments_source = std::get<std::string>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.program_segments_source; };
      k.push_back(d);
    }
    k.push_back(optional_number("program.table_smoothing", "(dimensionless chi-square bound of the table fit)",
                                {0.0, 1e9, false, false}, "SM",
                                [](Case& c) -> std::optional<double>& { return c.model.program.table_smoothing; },
                                "the number of table rows N for a periodic fit, 4 N for a stroke fitted from rest to rest (2 N with program.table_fit = quintic)"));
    {
      KeyDef d{"program.table_fit", Type::text,
               "the spline the table is fitted with: cubic (Reinsch, least Int S''^2, the thesis's; also when unset, "
               "and the JSON echo leaves it out then) or quintic (least Int S'''^2, the jerk: for tables of smooth "
               "laws, strokes fitted from rest to rest; default SM 2 N)",
               {}, names_of(table_spline_names()), "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.model.program.table_fit = value_of(table_spline_names(), "program.table_fit", std::get<std::string>(v));
      };
      // The default is written as unset: a case echo without it is the same run.
      d.empty_means_unset = true;
      d.get = [](const Case& c) -> CaseValue {
        return c.model.program.table_fit == TableSpline::cubic
                   ? std::string()
                   : std::string(name_of(table_spline_names(), c.model.program.table_fit));
      };
      k.push_back(d);
    }
    {
      KeyDef d{"program.table_breaks_deg", Type::number_list,
               "(cam angles in deg, increasing, where the table's acceleration steps: the fit keeps lift and slope continuous there)",
               {}, {}, "", {}, {}};
      d.set = [](Case& c, const CaseValue& v) { c.model.program.table_breaks_deg = std::get<std::vector<double>>(v); };
      d.get = [](const Case& c) -> CaseValue { return c.model.program.table_breaks_deg; };
      k.push_back(d);
    }
    k.push_back(optional_number("program.table_rounding_m", "m (the rounding of the tabulated lifts)",
                                {0.0, 0.01, true, false}, "",
                                [](Case& c) -> std::optional<double>& { return c.model.program.table_rounding_m; },
                                "read off the decimals of the table"));
    k.push_back(optional_number(
        "program.table_start_deg",
        "deg (the cam angle of the table's 0 deg: a row at table angle a is at cam angle a + this, past 360 wrapped, "
        "so a table whose lift event crosses 0 deg can start the cam on the base circle; 360 minus it must be a row's angle)",
        {0.0, 360.0, false, true}, "",
        [](Case& c) -> std::optional<double>& { return c.files.program_table_start_deg; },
        "0 (the table's angles are cam angles)"));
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
    k.push_back(optional_number("cam.contact_allowable_stress_Pa",
                                "Pa (a warning where the Hertz contact stress exceeds it)", positive(1e12), "",
                                [](Case& c) -> std::optional<double>& { return c.model.cam.contact_allowable_stress_Pa; },
                                "none: no check"));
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
               "path of a work-load CSV, columns cam_angle_deg and work_load_N, added to F_w; relative: in a case file to the case file's folder, in --set (or a JSON object or dict) to the current directory",
               {}, {}, "F_w(theta)", {}, {}};
      d.set = [](Case& c, const CaseValue& v) {
        c.files.work_load = std::get<std::string>(v);
        c.model.follower.work_load_table_deg.clear();
        c.model.follower.work_load_table_N.clear();
      };
      d.get = [](const Case& c) -> CaseValue { return c.files.work_load; };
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
    k.push_back(choice<SpringDampingSplit>("spring.damping_split", damping_split_names(), "",
                                           [](Case& c) -> SpringDampingSplit& { return c.model.spring.damping_split; }));
    k.push_back(choice<Analysis>("analysis", analysis_names(), "", [](Case& c) -> Analysis& { return c.analysis; }));
    k.push_back(choice<LiftErrorMode>("lift_error.mode", lift_error_mode_names(), "",
                                      [](Case& c) -> LiftErrorMode& { return c.lift_error.mode; }));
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
      // Every std::uint64_t is a seed (Monte Carlo derives its own); 2^53 is
      // only what a case file's number carries exactly.
      d.any_stored_value_valid = true;
      d.set = [](Case& c, const CaseValue& v) {
        c.lift_error.spec.seed = static_cast<std::uint64_t>(std::get<double>(v));
      };
      d.get = [](const Case& c) -> CaseValue { return static_cast<double>(c.lift_error.spec.seed); };
      k.push_back(d);
    }
    k.push_back(choice<NormalGenerator>("lift_error.generator", generator_names(), "RANDU + (A.9)",
                                        [](Case& c) -> NormalGenerator& { return c.lift_error.spec.generator; }));
    {
      KeyDef d{"lift_error.file", Type::text, "path of an inspection CSV; relative: in a case file to the case file's folder, in --set (or a JSON object or dict) to the current directory", {}, {}, "", {}, {}};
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
    k.push_back(number("lift_error.amplitude_m", "m", positive(0.001), "A, inspection_like SD (section 9.6)",
                       [](Case& c) -> double& { return c.lift_error.amplitude_m; }));
    k.push_back(number("lift_error.correlation_deg", "deg", positive(180.0), "l, inspection_like correlation length",
                       [](Case& c) -> double& { return c.lift_error.correlation_deg; }));
    k.push_back(choice<ErrorCorrelation>("lift_error.correlation", error_correlation_names(), "rho, inspection_like",
                                         [](Case& c) -> ErrorCorrelation& { return c.lift_error.correlation; }));
    k.push_back(choice<SolverMethod>("solver.method", solver_method_names(), "",
                                     [](Case& c) -> SolverMethod& { return c.solver.method; }));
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
    k.push_back(choice<CvodeMethod>("solver.cvode_method", cvode_method_names(), "",
                                    [](Case& c) -> CvodeMethod& { return c.solver.cvode_method; }));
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
  std::function<void(SegmentSpec&, const CaseValue&)> set;
  // The value a segment holds, or none where it takes the program's (an
  // unset field has nothing to check).
  std::function<std::optional<CaseValue>(const SegmentSpec&)> get;
};

const std::vector<SegmentField>& segment_fields() {
  using V = std::optional<CaseValue>;
  static const std::vector<SegmentField> f = {
      {"kind", Type::text, "", {}, names_of(segment_kind_names()), "none (required)",
       [](SegmentSpec& s, const CaseValue& v) {
         s.kind = value_of(segment_kind_names(), "program.segment.kind", std::get<std::string>(v));
       },
       [](const SegmentSpec& s) -> V { return CaseValue(name_of(segment_kind_names(), s.kind)); }},
      {"end_deg", Type::number, "deg", {0.0, 360.0, true, false}, {}, "none (required)",
       [](SegmentSpec& s, const CaseValue& v) { s.end_deg = std::get<double>(v); },
       [](const SegmentSpec& s) -> V { return CaseValue(s.end_deg); }},
      {"motion", Type::text, "", {}, motion_choices(false), "program.motion",
       [](SegmentSpec& s, const CaseValue& v) { s.motion = std::get<std::string>(v); },
       [](const SegmentSpec& s) -> V { return s.motion.empty() ? V() : V(CaseValue(s.motion)); }},
      {"lift_m", Type::number, "m", positive(1.0), {}, "program.lift_m",
       [](SegmentSpec& s, const CaseValue& v) { s.lift_m = std::get<double>(v); },
       [](const SegmentSpec& s) -> V { return s.lift_m == 0.0 ? V() : V(CaseValue(s.lift_m)); }},
      {"polynomial_coefficients", Type::number_list, "(c0, c1, ... of this segment's user_polynomial)", {}, {},
       "program.polynomial_coefficients",
       [](SegmentSpec& s, const CaseValue& v) { s.polynomial_coefficients = std::get<std::vector<double>>(v); },
       [](const SegmentSpec& s) -> V { return CaseValue(s.polynomial_coefficients); }},
      {"table_file", Type::text, "path of this segment's lift table CSV, motion = table; relative: in a case file to the case file's folder, in --set (or a JSON object or dict) to the current directory", {}, {},
       "none",
       // A path: kept with the case's files (Case::files), set by apply_segment_value.
       [](SegmentSpec& s, const CaseValue&) { s.table.reset(); },
       nullptr},
      {"table_smoothing", Type::number, "(dimensionless)", {0.0, 1e9, false, false}, {}, "program.table_smoothing",
       [](SegmentSpec& s, const CaseValue& v) { s.table_smoothing = std::get<double>(v); },
       [](const SegmentSpec& s) -> V { return s.table_smoothing ? V(CaseValue(*s.table_smoothing)) : V(); }},
      {"table_breaks_deg", Type::number_list, "(cam angles in deg, increasing, of this segment table's acceleration steps)", {}, {},
       "program.table_breaks_deg inside the segment",
       [](SegmentSpec& s, const CaseValue& v) { s.table_breaks_deg = std::get<std::vector<double>>(v); },
       [](const SegmentSpec& s) -> V { return CaseValue(s.table_breaks_deg); }},
      {"work_load_N", Type::number, "N (positive opposes the lift)", {-1e6, 1e6, false, false}, {}, "follower.work_load_N",
       [](SegmentSpec& s, const CaseValue& v) { s.work_load_N = std::get<double>(v); },
       [](const SegmentSpec& s) -> V { return s.work_load_N ? V(CaseValue(*s.work_load_N)) : V(); }},
  };
  return f;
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
  // model.kind reads back unset for its default (the JSON echo leaves it out).
  if (d.key == "model.kind") return "'" + std::string(name_of(model_kind_names(), ModelKind::seven_dof)) + "'";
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

bool is_path_key(const std::string& key) {
  return key == "program.table_file" || key == "follower.work_load_file" || key == "lift_error.file" ||
         key == "program.segment.table_file";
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
  c.program_segments_given = true;
  f->set(segments[index], v);
  if (f->name == "table_file") {
    std::vector<std::string>& files = c.files.segment_tables;
    if (files.size() < segments.size()) files.resize(segments.size());
    files[index] = std::get<std::string>(v);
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
  return e.mode == LiftErrorMode::simulated ? 35.0 : 0.0;  // section 5.4; section 5.3 (a)
}

SolverMethod parse_solver_method(std::string_view name) { return value_of(solver_method_names(), "solver.method", name); }
CvodeMethod parse_cvode_method(std::string_view name) {
  return value_of(cvode_method_names(), "solver.cvode_method", name);
}
LiftErrorMode parse_lift_error_mode(std::string_view name) {
  return value_of(lift_error_mode_names(), "lift_error.mode", name);
}
Analysis parse_analysis(std::string_view name) { return value_of(analysis_names(), "analysis", name); }
SegmentKind parse_segment_kind(std::string_view name) {
  return value_of(segment_kind_names(), "program.segment.kind", name);
}
std::string to_string(SolverMethod m) { return name_of(solver_method_names(), m); }
std::string to_string(CvodeMethod m) { return name_of(cvode_method_names(), m); }
std::string to_string(LiftErrorMode m) { return name_of(lift_error_mode_names(), m); }
std::string to_string(Analysis a) { return name_of(analysis_names(), a); }

double solver_rtol_min(SolverMethod m) {
  // The explicit Runge-Kutta drivers refuse rtol under 100 machine epsilons
  // (Hairer's DOPRI5 and DOP853 codes do the same): below it the error
  // estimate is rounding. CVODE takes any positive rtol.
  switch (m) {
    case SolverMethod::rk45: return Rk45Options::kLimits.min_rtol;
    case SolverMethod::dop853: return Dop853Options::kLimits.min_rtol;
    case SolverMethod::cvode: return CvodeOptions::kLimits.min_rtol;
    case SolverMethod::rk4: break;
  }
  return 0.0;
}

void check_case(const Case& c) {
  // Every key as a case file would give it: the same ranges and messages.
  for (const KeyDef& d : registry()) {
    if (d.any_stored_value_valid) continue;
    const CaseValue value = d.get(c);
    if (std::holds_alternative<std::string>(value) && d.type != Type::text) continue;  // an unset optional number
    if (d.empty_means_unset && std::get<std::string>(value).empty()) continue;
    checked(d.key, d.type, d.unit, d.range, d.choices, value);
  }
  const auto& segments = c.model.program.segments;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    for (const SegmentField& f : segment_fields()) {
      if (!f.get) continue;  // a path: any text
      if (const auto v = f.get(segments[i])) {
        checked("program.segment[" + std::to_string(i + 1) + "]." + f.name, f.type, f.unit, f.range, f.choices, *v);
      }
    }
  }
  validate_case(c);
}

namespace {

// Why a reduced model (model.kind one_mass or two_mass) does not read `key`
// (a key of a part it leaves out); empty for a key it reads, and for every
// key of seven_dof.
std::string unread_reason(ModelKind kind, const std::string& key) {
  if (kind == ModelKind::seven_dof) return "";
  if (key.rfind("camshaft.", 0) == 0) return "the cam is rigid and turns at the drive speed";
  if (key == "spring.surge" || key == "spring.damping_split") return "the return spring is massless";
  if (kind == ModelKind::one_mass && (key == "follower.stiffness_N_per_m" || key == "follower.damping_ratio")) {
    return "roller and follower are one rigid body";
  }
  return "";
}

// Such a key set to other than its default is refused, never ignored.
void check_reduced_model_keys(const Case& c) {
  if (c.model_kind == ModelKind::seven_dof) return;
  const std::string kind = std::string(name_of(model_kind_names(), c.model_kind));
  const Case defaults;
  for (const KeyDef& d : registry()) {
    const std::string why = unread_reason(c.model_kind, d.key);
    if (why.empty()) continue;
    const CaseValue value = d.get(c);
    if (value == d.get(defaults)) continue;
    throw_input_error(d.key,
                      "its default " + default_text(d) + " for model.kind = " + kind + " (" + why +
                          ": the model does not read the key; leave it out, or model.kind = seven_dof)",
                      show(value));
  }
}

}  // namespace

void validate_case(const Case& c) {
  check_reduced_model_keys(c);
  const double outputs = 360.0 / c.solver.output_step_deg;
  if (std::abs(outputs - std::round(outputs)) > 1e-9 * outputs) {
    throw_input_error("solver.output_step_deg", "a step in (0, 10] deg that divides 360 deg",
                      format_number(c.solver.output_step_deg));
  }
  const ProgramSpec& p = c.model.program;
  if (p.segments.empty() && (c.program_segments_given || p.motion != "table")) {
    throw_input_error("program.segment", "at least one segment covering 0-360 deg", "none");
  }
  if (c.program_segments_source == "found" && (p.motion != "table" || (c.files.program_table.empty() && !p.table))) {
    throw_input_error("program.segments_source",
                      "'found' only for a whole-cam lift table (program.motion = table with program.table_file)",
                      "'found' with program.motion = '" + p.motion + "'");
  }
  if (c.program_segments_source == "given" && p.motion == "table" && !c.program_segments_given) {
    throw_input_error("program.segments_source",
                      "segments listed in program.segment for 'given' (a whole-cam table without them finds its own)",
                      "'given' with no program.segment");
  }
  const double rtol_min = solver_rtol_min(c.solver.method);
  if (c.solver.rtol < rtol_min) {
    throw_input_error("solver.rtol",
                      "a number in [" + format_number(rtol_min) + ", 0.1) for solver.method = " +
                          to_string(c.solver.method) + " (the least it accepts)",
                      format_number(c.solver.rtol));
  }
  if (c.lift_error.mode == LiftErrorMode::simulated) {
    const double n = 360.0 / c.lift_error.spec.interval_deg;
    if (std::abs(n - std::round(n)) > 1e-9 * n || n < 4) {
      throw_input_error("lift_error.interval_deg", "an interval in (0, 30] deg that divides 360 deg",
                        format_number(c.lift_error.spec.interval_deg));
    }
  }
  if ((c.lift_error.mode == LiftErrorMode::inspection || c.lift_error.mode == LiftErrorMode::inspection_sampled) &&
      c.lift_error.file.empty()) {
    throw_input_error("lift_error.file", "the path of an inspection CSV for mode " + to_string(c.lift_error.mode),
                      "none");
  }
  if (c.solver.method == SolverMethod::rk4) {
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
    // A reduced model's echo leaves out the keys it does not read (they are
    // at their defaults: check_reduced_model_keys).
    if (!unread_reason(c.model_kind, d.key).empty()) continue;
    v.emplace_back(d.key, std::move(value));
  }
  return v;
}

}  // namespace coscad
