#include "reference/parameters.h"

namespace coscad {

ProgramSpec default_program() {
  ProgramSpec p;
  p.motion = "cycloidal";
  p.lift_m = 0.02540;
  p.segments = {
      {SegmentKind::dwell, 30.0, "", 0.0},
      {SegmentKind::rise, 150.0, "", 0.0},
      {SegmentKind::dwell, 210.0, "", 0.0},
      {SegmentKind::return_, 330.0, "", 0.0},
      {SegmentKind::dwell, 360.0, "", 0.0},
  };
  return p;
}

CamFollowerParameters thesis_basic_parameters() {
  CamFollowerParameters p;
  p.program = default_program();
  return p;
}

}  // namespace coscad
