// The reported cycle as CSV (coscad simulate --csv): one row per output
// grid point with cam angle, theoretical and actual follower acceleration,
// contact force, pressure angle, cam torque, cam speed, and every state;
// then the theoretical lift, velocity and jerk, the contact stress and the
// spring margin's forces and ratio (docs/model.md section 11.3).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/run.h"

namespace coscad {

// The CSV's columns as values (the Python module's trace): names in the
// CSV's order and one block holding every numeric column, column after
// column (column c at values[c * rows]), so a caller can hand each column
// on without copying. The text column "segment" (index segment_column; its
// slot in the block is left unwritten) is a code per row into
// segment_kinds, the kind names in the order they first occur.
struct TraceColumns {
  static constexpr std::size_t segment_column = 3;
  // The last column: S / Q, NaN (an empty cell in the CSV) where Q <= 0.
  static constexpr const char* spring_margin_name = "spring_margin";
  std::vector<std::string> names;
  std::size_t rows = 0;
  std::unique_ptr<double[]> values;  // names.size() x rows, column-major
  std::vector<std::string> segment_kinds;
  std::vector<std::uint8_t> segment_codes;  // rows
  const double* column(std::size_t c) const { return values.get() + c * rows; }
};
TraceColumns trace_columns(const SimulationResult& r);

std::string trace_csv(const SimulationResult& r);

}  // namespace coscad
