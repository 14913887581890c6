#include "validation/summary.h"

#include <nlohmann/json.hpp>

#include "validation/check.h"

namespace coscad {

nlohmann::json validation_summary_json(const std::vector<TableResult>& tables) {
  std::size_t passed = 0, failed = 0, explained = 0;
  std::vector<CheckResult> all;
  for (const TableResult& t : tables) {
    for (const CheckResult& c : t.checks) {
      (c.passed ? passed : c.explained ? explained : failed) += 1;
      all.push_back(c);
    }
  }
  return {{"checks", checks_to_json(all)}, {"passed", passed}, {"failed", failed}, {"explained", explained}};
}

}  // namespace coscad
