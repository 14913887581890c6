#include "reference/cam_program.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "reference/input_error.h"

namespace coscad {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

double wrap_angle_general(double theta) {
  if (theta >= 0.0 && theta < kTwoPi) return theta;
  // floor is far cheaper than fmod; the reduction is exact to rounding of
  // the product (1e-16 rad for the few cycles simulated).
  double w = theta - kTwoPi * std::floor(theta / kTwoPi);
  if (w < 0.0) w += kTwoPi;
  if (w >= kTwoPi) w -= kTwoPi;  // fmod of a value just below a multiple
  return w;
}

const char* segment_kind_name(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::dwell: return "dwell";
    case SegmentKind::rise: return "rise";
    case SegmentKind::fall: return "return";
  }
  return "?";
}

CamProgram::CamProgram(const ProgramSpec& spec) {
  if (!(std::isfinite(spec.lift_m) && spec.lift_m > 0.0 && spec.lift_m <= 1.0)) {
    throw_input_error("program.lift_m", "a lift in (0, 1] m", format_number(spec.lift_m));
  }
  if (spec.segments.empty()) {
    throw_input_error("program.segment", "at least one segment covering 0-360 deg", "none");
  }
  double start_deg = 0.0;
  double level = 0.0;
  const double level_tolerance = 1e-9 * spec.lift_m;  // rounding of typed lifts
  for (std::size_t i = 0; i < spec.segments.size(); ++i) {
    const SegmentSpec& s = spec.segments[i];
    const std::string key = "program.segment[" + std::to_string(i + 1) + "]";
    if (!(std::isfinite(s.end_deg) && s.end_deg > start_deg && s.end_deg <= 360.0)) {
      throw_input_error(key + ".end_deg",
                        "an angle in (" + format_number(start_deg) + ", 360] deg (after the previous end)",
                        format_number(s.end_deg));
    }
    Segment seg{s.kind, start_deg * kDegToRad, s.end_deg * kDegToRad, level, 0.0, nullptr};
    if (s.kind != SegmentKind::dwell) {
      const double travel = s.lift_m == 0.0 ? spec.lift_m : s.lift_m;
      if (!(std::isfinite(travel) && travel > 0.0 && travel <= 1.0)) {
        throw_input_error(key + ".lift_m", "a travel in (0, 1] m", format_number(travel));
      }
      seg.travel_m = travel;
      const std::string& motion = s.motion.empty() ? spec.motion : s.motion;
      try {
        seg.law = make_motion_law(motion, spec.polynomial_coefficients);
      } catch (const InputError& e) {
        throw InputError(key + "." + e.what());
      }
      level += s.kind == SegmentKind::rise ? travel : -travel;
      if (level < -level_tolerance) {
        throw_input_error(key, "a lift that stays at or above the base circle (s >= 0 m)",
                          "s = " + format_number(level) + " m at its end");
      }
    }
    max_level_ = std::max(max_level_, level);
    segments_.push_back(seg);
    start_deg = s.end_deg;
  }
  if (start_deg != 360.0) {
    throw_input_error("program.segment", "segments covering 0-360 deg (last end_deg = 360)",
                      "last end_deg = " + format_number(start_deg));
  }
  if (std::abs(level) > level_tolerance) {
    throw_input_error("program.segment", "a closed program (total rise = total return)",
                      "final lift " + format_number(level) + " m");
  }
  for (const Segment& seg : segments_) {
    const double beta = seg.end_rad - seg.start_rad;
    const double h = seg.kind == SegmentKind::rise ? seg.travel_m : -seg.travel_m;
    pieces_.push_back({seg.end_rad, seg.start_rad, 1.0 / beta, h / beta, h / (beta * beta),
                       h / (beta * beta * beta), h, seg.start_level_m, seg.law.get(),
                       seg.law ? seg.law->closed_form() : ClosedForm{}});
  }
}


bool CamProgram::is_upper_dwell(std::size_t index) const {
  const Segment& s = segments_[index];
  return s.kind == SegmentKind::dwell && max_level_ > 0.0 &&
         std::abs(s.start_level_m - max_level_) <= 1e-9 * max_level_;
}

std::vector<double> CamProgram::acceleration_discontinuities() const {
  std::vector<double> out;
  auto scale = [](const Segment& seg) {  // travel / beta^2, the law's acceleration unit
    if (seg.kind == SegmentKind::dwell) return 0.0;
    const double b = seg.end_rad - seg.start_rad;
    return seg.travel_m / (b * b);
  };
  auto accel = [&](const Segment& seg, double u) {
    if (seg.kind == SegmentKind::dwell) return 0.0;
    return (seg.kind == SegmentKind::rise ? 1.0 : -1.0) * scale(seg) * seg.law->at(u).a;
  };
  // A law's end acceleration is computed, so a zero comes out as rounding
  // (the cycloid's 2 pi sin(2 pi) is -2.4e-16, not 0). A step is a jump of
  // more than 1e-9 of the acceleration unit: rounding stays below 1e-15 of
  // it and every real step of the thesis laws is of order one.
  constexpr double kStepRelative = 1e-9;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& s = segments_[i];
    const double beta = s.end_rad - s.start_rad;
    // The start of this segment against the end of the previous one.
    const Segment& prev = segments_[(i + segments_.size() - 1) % segments_.size()];
    const double unit = std::max(scale(prev), scale(s));
    if (std::abs(accel(prev, 1.0) - accel(s, 0.0)) > kStepRelative * unit) out.push_back(s.start_rad);
    if (s.law) {
      for (double u : s.law->acceleration_steps()) out.push_back(s.start_rad + u * beta);
    }
  }
  return out;
}

}  // namespace coscad
