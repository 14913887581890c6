// The joint family J.inspection (data/validation/joint/inspection.toml;
// docs/model.md sections 9.6 and 15.1): Tables 6.12-6.14, the thesis's runs
// on one measured cam's 1 degree inspection data, judged as one draw of the
// inspection-like error at the parameters estimated from the thesis's own
// Table 6.12 (validation/inspection_estimate.h). Every realisation i
// (lift_error.seed = seed + i) runs the seven motions; its 105 values are
// Table 6.12's and 6.13's criteria and Table 6.14's ratings, ranked from
// that realisation's own criteria by the rule of `coscad study ratings`.
// The distance, the best realisation and the leave-one-out percentile are
// the joint suite's (validation/joint_suite.h).
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "engine/case.h"
#include "validation/inspection_estimate.h"
#include "validation/joint_suite.h"

namespace coscad {

struct InspectionFamilySpec {
  std::string file, id, title, why;
  std::size_t samples = 200;
  std::uint64_t seed = 1;
  std::vector<std::string> tables;      // the table specs, relative to data/validation
  std::vector<std::string> settings;    // the base case (program of Table 6.12, mode inspection_like)
  InspectionLikeModel model;            // the estimate (its [estimate] table)
  ParameterInterval amplitude_m, correlation_deg;  // as stored
  EstimateGrid grid;                    // how it was estimated
  std::vector<JointFigureRequest> figures;
};

// A family file with `model = "inspection_like"`.
bool is_inspection_family(const std::filesystem::path& file);
// Throws InputError naming the file and key for a malformed family.
InspectionFamilySpec read_inspection_family(const std::filesystem::path& file);
Case inspection_family_case(const InspectionFamilySpec& f);

// `samples` > 0 overrides the family's N.
JointFamilyResult run_inspection_family(const InspectionFamilySpec& f, const std::filesystem::path& validation_dir,
                                        std::size_t samples, const std::function<void(const std::string&)>& progress);

}  // namespace coscad
