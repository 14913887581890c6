// The reported cycle as CSV (coscad simulate --csv): one row per output
// grid point with cam angle, theoretical and actual follower acceleration,
// contact force, pressure angle, cam torque, cam speed, and every state.
#pragma once

#include <string>
#include <vector>

#include "engine/run.h"

namespace coscad {

// The CSV's columns as values (the Python module's trace): names in the
// CSV's order; `values[i]` holds column i, except the text column "segment"
// (index segment_column), whose kind names are in `segment`.
struct TraceColumns {
  static constexpr std::size_t segment_column = 3;
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;
  std::vector<std::string> segment;
};
TraceColumns trace_columns(const SimulationResult& r);

std::string trace_csv(const SimulationResult& r);

}  // namespace coscad
