// The outcome of validation tables as JSON, as `coscad validate --json`
// writes it without the wall time: {"checks": [...], "passed", "failed",
// "explained"} (explained values count as neither passed nor failed).
#pragma once

#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "validation/table_suite.h"

namespace coscad {

nlohmann::json validation_summary_json(const std::vector<TableResult>& tables);

}  // namespace coscad
