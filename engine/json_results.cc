#include "engine/json_results.h"

#include <array>
#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "engine/case_keys.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

nlohmann::json value_to_json(const CaseValue& v) {
  struct Visitor {
    nlohmann::json operator()(double d) const { return d; }
    nlohmann::json operator()(bool b) const { return b; }
    nlohmann::json operator()(const std::string& s) const { return s; }
    nlohmann::json operator()(const std::vector<double>& l) const { return l; }
  };
  return std::visit(Visitor{}, v);
}

template <class T>
void put(nlohmann::json& j, const char* name, const std::optional<T>& v) {
  if (v) j[name] = *v;
}

// A value with its cam angle: the value under `name` in `value`, the angle
// under the same name in `angle` (the NAME_UNIT / NAME_cam_angle_deg pairs).
void put_at(nlohmann::json& value, nlohmann::json& angle, const char* name, const std::optional<AtAngle>& a) {
  if (a) value[name] = a->value, angle[name] = a->cam_angle_deg;
}

// The pair NAME_UNIT {..} and NAME_cam_angle_deg {..} into j, if not empty.
void put_pair(nlohmann::json& j, const std::string& value_name, const std::string& angle_name,
              nlohmann::json value, nlohmann::json angle) {
  if (value.empty()) return;
  j[value_name] = std::move(value);
  j[angle_name] = std::move(angle);
}

// SVAJ of one segment (theory's `segments`).
nlohmann::json segment_extrema_to_json(const SegmentExtrema& e) {
  nlohmann::json j{{"index", e.index + 1},
                   {"kind", segment_kind_name(e.kind)},
                   {"start_deg", e.start_deg},
                   {"end_deg", e.end_deg}};
  const std::pair<const char*, const SignedExtrema*> quantities[] = {{"lift", &e.lift_m},
                                                                     {"velocity", &e.velocity_m_per_s},
                                                                     {"acceleration", &e.acceleration_m_per_s2},
                                                                     {"jerk", &e.jerk_m_per_s3}};
  const char* units[] = {"_m", "_m_per_s", "_m_per_s2", "_m_per_s3"};
  for (std::size_t q = 0; q < 4; ++q) {
    const auto& [name, x] = quantities[q];
    j[std::string(name) + units[q]] = {{"max", x->max.value}, {"min", x->min.value}};
    j[std::string(name) + "_cam_angle_deg"] = {{"max", x->max.cam_angle_deg}, {"min", x->min.cam_angle_deg}};
  }
  return j;
}

// The flights (engine/flights.h), one object each; a flight without a
// re-contact in the reported cycle has only its lift-off.
nlohmann::json flights_to_json(const SimulationResult& r) {
  nlohmann::json out = nlohmann::json::array();
  const auto& segments = r.program->segments();
  for (const Flight& f : r.flights) {
    nlohmann::json j{{"lift_off", {{"time_s", f.lift_off_time_s},
                                   {"cam_angle_deg", f.lift_off_cam_angle_deg},
                                   {"drive_angle_deg", f.lift_off_drive_angle_deg},
                                   {"segment", f.lift_off_segment + 1},
                                   {"kind", segment_kind_name(segments[f.lift_off_segment].kind)}}},
                     {"landed", f.landed}};
    if (f.landed) {
      j["recontact"] = {{"time_s", f.recontact_time_s},
                        {"cam_angle_deg", f.recontact_cam_angle_deg},
                        {"drive_angle_deg", f.recontact_drive_angle_deg},
                        {"segment", f.recontact_segment + 1},
                        {"kind", segment_kind_name(segments[f.recontact_segment].kind)},
                        {"next_cycle", f.wraps}};
      j["duration_s"] = f.duration_s;
      j["duration_deg"] = f.duration_deg;
      j["separation_max_m"] = f.separation_max_m;
      j["separation_max_cam_angle_deg"] = f.separation_max_cam_angle_deg;
      j["recontact_velocity_m_per_s"] = f.recontact_velocity_m_per_s;
      j["landing_force_max_N"] = f.landing_force_max_N;
      j["landing_force_max_cam_angle_deg"] = f.landing_force_max_cam_angle_deg;
    }
    out.push_back(j);
  }
  return out;
}

}  // namespace

nlohmann::json case_to_json(const Case& c, const CamProgram* used) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, value] : resolved_case_values(c)) {
    // An unused text or list (no inspection file, no user coefficients) is
    // left out rather than written as an empty placeholder, so the echo is a
    // case file that runs as it is; integers are written as integers.
    if (const auto* s = std::get_if<std::string>(&value); s && s->empty()) continue;
    if (const auto* l = std::get_if<std::vector<double>>(&value); l && l->empty()) continue;
    const nlohmann::json jv = is_integer_key(key) ? nlohmann::json(static_cast<std::int64_t>(std::get<double>(value)))
                                                  : value_to_json(value);
    j[nlohmann::json::json_pointer("/" + [&key = key] {
      std::string p = key;
      for (char& ch : p) if (ch == '.') ch = '/';
      return p;
    }())] = jv;
  }
  nlohmann::json segments = nlohmann::json::array();
  const bool found = finds_program_segments(c);
  if (found && used) {
    for (const SegmentSpec& s : used->segment_specs()) {
      segments.push_back({{"kind", segment_kind_name(s.kind)}, {"end_deg", s.end_deg}});
    }
  }
  for (std::size_t i = 0; !found && i < c.model.program.segments.size(); ++i) {
    const SegmentSpec& s = c.model.program.segments[i];
    nlohmann::json seg{{"kind", segment_kind_name(s.kind)}, {"end_deg", s.end_deg}};
    if (!s.motion.empty()) seg["motion"] = s.motion;
    if (s.lift_m != 0.0) seg["lift_m"] = s.lift_m;
    if (!s.polynomial_coefficients.empty()) seg["polynomial_coefficients"] = s.polynomial_coefficients;
    if (i < c.files.segment_tables.size() && !c.files.segment_tables[i].empty()) {
      seg["table_file"] = c.files.segment_tables[i];
    }
    if (s.table_smoothing) seg["table_smoothing"] = *s.table_smoothing;
    if (!s.table_breaks_deg.empty()) seg["table_breaks_deg"] = s.table_breaks_deg;
    if (s.work_load_N) seg["work_load_N"] = *s.work_load_N;
    segments.push_back(seg);
  }
  if (!segments.empty()) j["program"]["segment"] = segments;
  if (used) j["program"]["segments_source"] = found ? "found" : "given";
  return j;
}

nlohmann::json criteria_to_json(const Criteria& c) {
  nlohmann::json j;
  j["rms_deviation_m_per_s2"] = c.rms_deviation_m_per_s2;
  nlohmann::json peak = nlohmann::json::object();
  put(peak, "rise", c.peak_deviation_rise_m_per_s2);
  put(peak, "return", c.peak_deviation_return_m_per_s2);
  if (!peak.empty()) j["peak_deviation_m_per_s2"] = peak;
  nlohmann::json force = nlohmann::json::object();
  put(force, "rise_max", c.contact_force_rise_max_N);
  put(force, "rise_min", c.contact_force_rise_min_N);
  put(force, "upper_dwell_max", c.contact_force_upper_dwell_max_N);
  put(force, "return_max", c.contact_force_return_max_N);
  put(force, "return_min", c.contact_force_return_min_N);
  // Over the whole cycle, with their cam angles (docs/model.md section 12).
  nlohmann::json force_at = nlohmann::json::object();
  put_at(force, force_at, "max", c.contact_force_max_N);
  put_at(force, force_at, "min", c.contact_force_min_N);
  if (!force.empty()) j["contact_force_N"] = force;
  if (!force_at.empty()) j["contact_force_cam_angle_deg"] = force_at;
  nlohmann::json stress = nlohmann::json::object(), stress_at = nlohmann::json::object();
  put_at(stress, stress_at, "max", c.contact_stress_max_Pa);
  put_pair(j, "contact_stress_Pa", "contact_stress_cam_angle_deg", stress, stress_at);
  nlohmann::json margin = nlohmann::json::object(), margin_at = nlohmann::json::object();
  put_at(margin, margin_at, "min", c.spring_margin_min);
  put_pair(j, "spring_margin", "spring_margin_cam_angle_deg", margin, margin_at);
  nlohmann::json torque = nlohmann::json::object();
  put(torque, "rise_max", c.cam_torque_rise_max_N_m);
  put(torque, "return_min", c.cam_torque_return_min_N_m);
  if (!torque.empty()) j["cam_torque_N_m"] = torque;
  j["speed_variation_pct"] = c.speed_variation_pct;
  nlohmann::json jump = nlohmann::json::object();
  put(jump, "rise", c.jump_rise);
  put(jump, "return", c.jump_return);
  if (!jump.empty()) j["jump"] = jump;
  put(j, "max_rate_of_deviation_mm_per_deg", c.max_rate_of_deviation_mm_per_deg);
  return j;
}

// What each lift table's fit used and how far it departs from the table.
nlohmann::json table_fits_to_json(const std::vector<TableFitSummary>& fits) {
  nlohmann::json a = nlohmann::json::array();
  const auto steps = [](const std::vector<TableStep>& v) {
    nlohmann::json s = nlohmann::json::array();
    for (const TableStep& b : v) {
      s.push_back({{"angle_deg", b.angle_deg},
                   {"step_m_per_rad2", b.step_m_per_rad2},
                   {"step_sd_m_per_rad2", b.step_sd_m_per_rad2},
                   {"source", b.given ? "program.table_breaks_deg" : "found"}});
    }
    return s;
  };
  for (const TableFitSummary& f : fits) {
    const std::string sm_source =
        !f.smoothing_default          ? "given"
        : f.smoothing_per_point == 1.0 ? "default: the number of points"
                                       : "default: " + format_number(f.smoothing_per_point) + " times the number of points";
    a.push_back({{"file", f.source},
                 {"periodic", f.periodic},
                 {"start_deg", f.start_deg},
                 {"end_deg", f.end_deg},
                 {"rows", f.rows},
                 {"points", f.points},
                 {"rounding_m", f.rounding_m},
                 {"rounding_source", f.rounding_stated ? "program.table_rounding_m" : "decimals of the table"},
                 {"dy_m", f.dy_m},
                 {"spline", table_spline_name(f.spline)},
                 {"smoothing", f.smoothing},
                 {"smoothing_source", sm_source},
                 {"max_deviation_m", f.max_deviation_m},
                 {"rms_deviation_m", f.rms_deviation_m},
                 {"acceleration_steps", steps(f.breaks)},
                 {"smoothed_acceleration_steps", steps(f.smoothed_steps)}});
  }
  return a;
}

void add_program_reports(nlohmann::json& j, const std::vector<TableFitSummary>& fits,
                         const std::vector<std::string>& warnings) {
  if (!fits.empty()) j["lift_tables"] = table_fits_to_json(fits);
  if (!warnings.empty()) j["program_warnings"] = warnings;
}

nlohmann::json simulation_to_json(const SimulationResult& r, bool include_timing) {
  nlohmann::json j;
  j["case"] = case_to_json(r.resolved, r.program.get());
  j["criteria"] = criteria_to_json(r.criteria);
  j["derived"] = {
      {"cam_mass_kg", r.derived.cam.mass_kg},
      {"cam_inertia_kg_m2", r.derived.cam.inertia_kg_m2},
      {"contact_stiffness_base_N_per_m", r.derived.contact_stiffness_base_N_per_m},
      {"preload_N", r.derived.preload_N},
  };
  j["lift_error"] = {{"mode", to_string(r.resolved.lift_error.mode)}, {"points", r.lift_error_knots}};
  add_program_reports(j, r.table_fits, r.program_warnings);
  const SolverSettings& s = r.resolved.solver;
  j["solver"] = {
      {"method", to_string(s.method)},
      {"output_step_deg", s.output_step_deg},
      {"steps", r.stats.steps},
      {"rhs_evaluations", r.stats.rhs_evaluations},
      {"events", r.events_located},
      {"reported_cycle", r.resolved.cycles},
      // The instruction set this code was compiled for, as the compiler's
      // predefined macros say (cmake/instruction_set.cmake, plus whatever
      // CMAKE_CXX_FLAGS adds): x86-64 (the portable default), x86-64-v2/v3/v4,
      // or the build's processor elsewhere. RK45 and DOP853 results agree to
      // the bit only between builds with the same one.
      {"instruction_set",
#if defined(__x86_64__) && defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512CD__) && \
    defined(__AVX512DQ__) && defined(__AVX512VL__)
       "x86-64-v4"
#elif defined(__x86_64__) && defined(__AVX2__) && defined(__FMA__) && defined(__BMI2__)
       "x86-64-v3"
#elif defined(__x86_64__) && defined(__SSE4_2__) && defined(__POPCNT__)
       "x86-64-v2"
#elif defined(__x86_64__)
       "x86-64"
#else
       COSCAD_INSTRUCTION_SET
#endif
      },
  };
  if (include_timing) j["solver"]["wall_time_s"] = r.wall_time_s;
  if (s.method == SolverMethod::rk4) {
    j["solver"]["step_deg"] = s.step_deg;
  } else {
    j["solver"]["rtol"] = s.rtol;
    j["solver"]["atol"] = s.atol;
    if (s.method == SolverMethod::cvode) j["solver"]["cvode_method"] = to_string(s.cvode_method);
    if (s.method == SolverMethod::rk45) j["solver"]["rk45_beta"] = s.rk45_beta;
  }
  // Events of the reported cycle: lift-off and re-contact angles, and the
  // count per segment.
  nlohmann::json lift_off = nlohmann::json::array(), recontact = nlohmann::json::array();
  const auto& segments = r.program->segments();
  std::vector<std::array<std::size_t, 3>> counts(segments.size(), {0, 0, 0});
  for (const SolverEvent& e : r.events) {
    if (e.kind == "lift_off") lift_off.push_back(e.cam_angle_deg), counts[e.segment][0]++;
    else if (e.kind == "recontact") recontact.push_back(e.cam_angle_deg), counts[e.segment][1]++;
    else counts[e.segment][2]++;
  }
  nlohmann::json per_segment = nlohmann::json::array();
  for (std::size_t i = 0; i < segments.size(); ++i) {
    per_segment.push_back({{"segment", i + 1},
                           {"kind", segment_kind_name(segments[i].kind)},
                           {"lift_offs", counts[i][0]},
                           {"recontacts", counts[i][1]},
                           {"friction_reversals", counts[i][2]}});
  }
  if (r.state_size > 0) {
    j["events"] = {{"lift_off_deg", lift_off}, {"recontact_deg", recontact}, {"per_segment", per_segment}};
    j["flights"] = flights_to_json(r);
  }
  return j;
}

nlohmann::json theory_to_json(const TheoryResult& r) {
  nlohmann::json j;
  j["case"] = case_to_json(r.resolved, r.program.get());
  j["velocity_max_m_per_s"] = r.maxima.velocity_m_per_s;
  j["acceleration_max_m_per_s2"] = r.maxima.acceleration_m_per_s2;
  j["pressure_angle_max_deg"] = r.maxima.pressure_angle_deg;
  j["cam_torque_max_N_m"] = r.maxima.cam_torque_N_m;
  j["jerk_max_m_per_s3"] = r.maxima.jerk_m_per_s3;
  j["cam_mass_kg"] = r.derived.cam.mass_kg;
  j["cam_inertia_kg_m2"] = r.derived.cam.inertia_kg_m2;
  j["contact_stiffness_base_N_per_m"] = r.derived.contact_stiffness_base_N_per_m;
  j["preload_N"] = r.derived.preload_N;
  j["natural_frequencies_rad_per_s"] = {
      {"torsional", r.frequencies.torsional_rad_per_s},
      {"follower", r.frequencies.follower_rad_per_s},
      {"spring", r.frequencies.spring_rad_per_s},
  };
  j["modal_frequencies_rad_per_s"] = r.modal_frequencies;
  j["spring_modes_rad_per_s"] = r.spring_modes;
  j["spring_modes_closed_form_rad_per_s"] = r.spring_modes_closed_form;
  add_program_reports(j, r.table_fits, r.program_warnings);
  // The cam as cut (reference/cam_geometry.h): signed pressure angle per
  // stroke, radii of curvature, undercut; each with the cam angle.
  const CamGeometryReport& g = r.geometry.report;
  nlohmann::json pa{{"base_circle", g.base_circle_pressure_deg}}, pa_at = nlohmann::json::object();
  put_at(pa, pa_at, "rise_max", g.rise_pressure_max_deg);
  put_at(pa, pa_at, "return_min", g.return_pressure_min_deg);
  j["pressure_angle_deg"] = pa;
  j["pressure_angle_cam_angle_deg"] = pa_at;
  nlohmann::json rc = nlohmann::json::object(), rc_at = nlohmann::json::object();
  put_at(rc, rc_at, "pitch_min", g.pitch_convex_min_m);
  put_at(rc, rc_at, "surface_convex_min", g.surface_convex_min_m);
  put_at(rc, rc_at, "surface_concave_min", g.surface_concave_min_m);
  j["radius_of_curvature_m"] = rc;
  j["radius_of_curvature_cam_angle_deg"] = rc_at;
  j["undercut"] = g.undercut;
  if (g.surface_doubles_back_deg) j["surface_doubles_back_cam_angle_deg"] = *g.surface_doubles_back_deg;
  j["geometry_lift"] = r.geometry.machined ? "machined" : "ideal";
  j["warnings"] = r.geometry.warnings;
  // The designer's numbers (docs/model.md sections 12.2, 12.3, 13.3): the
  // rigid follower's contact stress and spring margin, SVAJ per segment.
  nlohmann::json stress{{"preload", r.rigid.contact_stress_preload_Pa}}, stress_at = nlohmann::json::object();
  if (r.rigid.contact_stress_max_Pa && std::isfinite(r.rigid.contact_stress_max_Pa->value)) {
    put_at(stress, stress_at, "max", r.rigid.contact_stress_max_Pa);
  }
  j["contact_stress_Pa"] = stress;
  j["contact_stress_cam_angle_deg"] = stress_at;
  nlohmann::json margin = nlohmann::json::object(), margin_at = nlohmann::json::object();
  put_at(margin, margin_at, "min", r.rigid.spring_margin_min);
  put_pair(j, "spring_margin", "spring_margin_cam_angle_deg", margin, margin_at);
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentExtrema& e : r.segments) segments.push_back(segment_extrema_to_json(e));
  j["segments"] = segments;
  return j;
}

const nlohmann::json* json_at(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* node = &j;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = std::min(dotted.find('.', start), dotted.size());
    const std::string part = dotted.substr(start, dot - start);
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos &&
               std::stoul(part) < node->size()) {
      node = &(*node)[std::stoul(part)];
    } else {
      return nullptr;
    }
    start = dot + 1;
  }
  return node;
}

}  // namespace coscad
