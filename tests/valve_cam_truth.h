// The true curve of scripts/make-valve-cam-table (data/cases/
// valve_cam_0p5deg.csv) as a program of laws: base circle, a 0.25 mm
// cycloidal ramp, an 8.75 mm 4-5-6-7 flank, and the mirror images.
#pragma once

#include "reference/cam_program.h"

namespace coscad::test {

inline ProgramSpec valve_cam_truth() {
  ProgramSpec truth;
  truth.lift_m = 0.25e-3;
  truth.segments = {{SegmentKind::dwell, 60.0},
                    {SegmentKind::rise, 90.0, "cycloidal", 0.25e-3},
                    {SegmentKind::rise, 180.0, "polynomial_4567", 8.75e-3},
                    {SegmentKind::return_, 270.0, "polynomial_4567", 8.75e-3},
                    {SegmentKind::return_, 300.0, "cycloidal", 0.25e-3},
                    {SegmentKind::dwell, 360.0}};
  return truth;
}

}  // namespace coscad::test
