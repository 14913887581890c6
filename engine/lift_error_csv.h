// The lift-error realisations of coscad lift-error and their CSV: cam angle
// (deg), then one lift-error column (m) per realisation, after '#' lines
// naming the case's lift error: the inspection-table format that
// lift_error.file reads back (engine/inspection_file.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "engine/case.h"
#include "engine/setup.h"
#include "reference/lift_error.h"

namespace coscad {

// `realisations` discrete errors of the setup's lift error: one keeps the
// case's own seed; several derive theirs from it as montecarlo does
// (realisation_seed(seed, i)).
std::vector<DiscreteLiftError> lift_error_realisations(const Setup& setup, std::size_t realisations);

// The CSV text of the realisations of `c` (all on the same cam angles).
std::string lift_error_csv(const Case& c, const std::vector<DiscreteLiftError>& realisations);

}  // namespace coscad
