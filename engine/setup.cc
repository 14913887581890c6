#include "engine/setup.h"

#include <algorithm>
#include <limits>
#include <numbers>

#include "engine/case_keys.h"
#include "engine/inspection_file.h"
#include "engine/lift_table_file.h"
#include "reference/cam_follower_system.h"
#include "reference/reduced_follower_system.h"
#include "reference/input_error.h"

namespace coscad {
namespace {

// The program as the model reads it: a whole-cam table without given
// segments finds its own, and every table the case names is read here, once.
ProgramSpec program_spec(const Case& c) {
  ProgramSpec spec = c.model.program;
  if (finds_program_segments(c)) spec.segments.clear();
  const CaseFiles& files = c.files;
  if (!files.program_table.empty() && !spec.table) {
    spec.table = std::make_shared<const LiftTable>(read_program_table(c));
  }
  for (std::size_t i = 0; i < spec.segments.size() && i < files.segment_tables.size(); ++i) {
    SegmentSpec& s = spec.segments[i];
    const std::string& file = files.segment_tables[i];
    if (!file.empty() && !s.table) {
      s.table = std::make_shared<const LiftTable>(
          read_lift_table_file(file, "program.segment[" + std::to_string(i + 1) + "].table_file"));
    }
  }
  return spec;
}

// The model's parameters: the case's, with the built program's spec and the
// work-load table's rows.
CamFollowerParameters model_parameters(const Case& c, const ProgramSpec& spec) {
  CamFollowerParameters p = c.model;
  p.program = spec;
  FollowerParameters& f = p.follower;
  const std::string& file = c.files.work_load;
  if (!file.empty() && f.work_load_table_deg.empty()) {
    const WorkLoadTable w = parse_work_load_text(read_text_file(file, "follower.work_load_file"), file);
    f.work_load_table_deg = w.angle_deg;
    f.work_load_table_N = w.load_N;
  }
  return p;
}

// The cam whose pressure angle and segments shape the simulated error: the
// program itself, or the same program cut to `reference_motion`.
std::shared_ptr<const CamProgram> shape_program(const Case& c, const std::shared_ptr<const CamProgram>& ideal) {
  if (c.lift_error.reference_motion == "program") return ideal;
  ProgramSpec spec = c.model.program;
  spec.motion = c.lift_error.reference_motion;
  if (c.model.program.motion == "table") {
    // A whole-cam table: its segments (given, or found in it) with the
    // travels the table gives them. The fit's levels drift within the
    // rounding over a found dwell, so the last stroke takes up what keeps
    // the law program closed (micrometres, immaterial to the shape).
    spec.segments = ideal->segment_specs();
    spec.table.reset();
    double closure = 0.0;
    std::size_t last_move = spec.segments.size();
    for (std::size_t i = 0; i < spec.segments.size(); ++i) {
      SegmentSpec& s = spec.segments[i];
      s.table.reset();
      s.lift_m = ideal->segments()[i].travel_m;
      if (s.kind == SegmentKind::dwell) continue;
      closure += s.kind == SegmentKind::rise ? s.lift_m : -s.lift_m;
      last_move = i;
    }
    if (last_move < spec.segments.size()) {
      SegmentSpec& s = spec.segments[last_move];
      s.lift_m += s.kind == SegmentKind::rise ? -closure : closure;
    }
  }
  for (SegmentSpec& s : spec.segments) s.motion.clear();
  return std::make_shared<const CamProgram>(spec);
}

Excitation build_excitation(const Setup& s) {
  const LiftErrorCase& e = s.resolved.lift_error;
  if (e.mode == LiftErrorMode::none) return {};
  const double sm = effective_smoothing(e);
  MachinedLift m;
  if (e.mode == LiftErrorMode::simulated) {
    m = s.error_plan->machine(s.error_plan->draw(e.spec.seed, e.spec.generator), sm);
  } else if (e.mode == LiftErrorMode::inspection_like) {
    InspectionLikeSpec like;
    like.amplitude_m = e.amplitude_m, like.correlation_deg = e.correlation_deg, like.correlation = e.correlation;
    like.seed = e.spec.seed, like.generator = e.spec.generator;
    m = inspection_machined_lift(s.program, inspection_like_lift_error(like), sm);
  } else {
    const InspectionTable& table = *s.inspection;
    DiscreteLiftError knots;
    if (e.mode == LiftErrorMode::inspection) {
      if (static_cast<std::size_t>(e.column) > table.realisations_m.size()) {
        throw_input_error("lift_error.column",
                          "an error column 1.." + std::to_string(table.realisations_m.size()) + " of '" + e.file + "'",
                          std::to_string(e.column));
      }
      knots = {table.angle_rad, table.realisations_m[static_cast<std::size_t>(e.column) - 1],
               std::vector<double>(table.angle_rad.size(), e.spec.waviness_sd_m)};
    } else {
      knots = draw_realisation(inspection_statistics(table.angle_rad, table.realisations_m), e.spec.seed,
                               e.spec.generator, e.spec.waviness_sd_m);
    }
    m = inspection_machined_lift(s.program, knots, sm);
  }
  return {m.lift, m.max_rate_of_deviation_mm_per_deg, m.knots};
}

// The closest two knots of the machined lift's error or two rows of a lift
// table [deg] (infinite without either).
double finest_spacing_deg(const std::vector<double>& angles, double to_deg) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < angles.size(); ++k) d = std::min(d, (angles[k] - angles[k - 1]) * to_deg);
  return d;
}

CamGeometryCheck check_cam(const Setup& s) {
  const CamGeometry g = make_cam_geometry(s.resolved.model.cam);
  CamGeometryCheck out;
  out.machined = s.excitation.lift != nullptr;
  // The coarse-to-fine scan finds the exhaustive scan's points when every
  // feature of the lift is at least its first level wide
  // (kGeometryCoarseStepDeg, docs/geometry.md "How the scan works"): a
  // lift error on knots, or a table on rows, closer than that takes the
  // exhaustive scan.
  const double finest = std::min(s.table_row_spacing_deg,
                                 finest_spacing_deg(s.excitation.knots.angle_rad, 180.0 / std::numbers::pi));
  out.report = finest < kGeometryCoarseStepDeg ? analyse_cam_geometry_exhaustive(g, s.machined_lift(), *s.program)
                                               : analyse_cam_geometry(g, s.machined_lift(), *s.program);
  out.warnings = pressure_angle_warnings(out.report, s.resolved.model.cam.pressure_angle_limit_deg);
  return out;
}

// The realisation-dependent part: excitation, cam check, model.
void build_realisation(Setup& s, const CamFollowerParameters& params) {
  s.excitation = build_excitation(s);
  s.cam = check_cam(s);
  if (s.resolved.model_kind == ModelKind::seven_dof) {
    s.system = std::make_shared<const CamFollowerSystem>(params, s.program, s.excitation.lift);
    s.reduced.reset();
    return;
  }
  // A reduced model: its spring is massless (docs/model.md section 18).
  CamFollowerParameters massless = params;
  massless.spring.surge = false;
  s.system = std::make_shared<const CamFollowerSystem>(massless, s.program, s.excitation.lift);
  s.reduced = std::make_shared<const ReducedFollowerSystem>(s.system, s.resolved.model_kind);
}

}  // namespace

const LiftProfile& Setup::machined_lift() const {
  return excitation.lift ? *excitation.lift : static_cast<const LiftProfile&>(*program);
}

// With program.segments_source = found and segments listed (a JSON echo
// read back), the listed segments must be the ones found: kind and end only.
void check_listed_against_found(const Case& c, const CamProgram& program) {
  if (!(c.program_segments_given && c.program_segments_source == "found")) return;
  const std::vector<SegmentSpec>& listed = c.model.program.segments;
  const std::vector<SegmentSpec>& found = program.segment_specs();
  auto text = [](const std::vector<SegmentSpec>& v) {
    std::string t;
    for (const SegmentSpec& s : v) t += (t.empty() ? "" : ", ") + std::string(segment_kind_name(s.kind)) + " to " + format_number(s.end_deg);
    return t;
  };
  bool same = listed.size() == found.size();
  for (std::size_t i = 0; same && i < listed.size(); ++i) {
    const SegmentSpec& s = listed[i];
    same = s.kind == found[i].kind && s.end_deg == found[i].end_deg && (s.motion.empty() || s.motion == "table") &&
           s.lift_m == 0.0 && s.polynomial_coefficients.empty() && !s.table && !s.table_smoothing && !s.work_load_N &&
           (i >= c.files.segment_tables.size() || c.files.segment_tables[i].empty());
  }
  if (!same) {
    throw_input_error("program.segment",
                      "the segments found in the table for program.segments_source = found, kind and end_deg only (" +
                          text(found) + " deg), or program.segments_source = given",
                      text(listed) + " deg");
  }
}

Setup resolve(const Case& c) {
  check_case(c);
  Setup s;
  s.resolved = c;
  const ProgramSpec spec = program_spec(c);
  s.program = std::make_shared<const CamProgram>(spec);
  check_listed_against_found(c, *s.program);
  if (spec.table) s.table_row_spacing_deg = finest_spacing_deg(spec.table->angle_deg, 1.0);
  for (const SegmentSpec& seg : spec.segments) {
    if (seg.table) s.table_row_spacing_deg = std::min(s.table_row_spacing_deg, finest_spacing_deg(seg.table->angle_deg, 1.0));
  }
  const LiftErrorMode mode = c.lift_error.mode;
  if (mode == LiftErrorMode::simulated) {
    s.error_shape = shape_program(c, s.program);
    s.error_plan = std::make_shared<const SimulatedLiftErrorPlan>(s.program, s.error_shape,
                                                                  make_cam_geometry(c.model.cam), c.lift_error.spec);
  }
  if (mode == LiftErrorMode::inspection || mode == LiftErrorMode::inspection_sampled) {
    s.inspection = std::make_shared<const InspectionTable>(read_inspection_file(c.lift_error.file));
  }
  build_realisation(s, model_parameters(c, spec));
  return s;
}

Setup with_lift_error_seed(const Setup& base, std::uint64_t seed) {
  Setup s = base;
  s.resolved.lift_error.spec.seed = seed;
  if (is_random(base.resolved.lift_error.mode)) {
    build_realisation(s, base.system->parameters());
  }
  return s;
}

void require_cuttable(const Setup& s) {
  if (s.cam.report.refused()) {
    throw UndercutError(undercut_message(make_cam_geometry(s.resolved.model.cam), s.cam.report));
  }
}

}  // namespace coscad
