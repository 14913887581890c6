// Thesis-table checks as data. A table spec (data/validation/*.toml) names
// a transcribed table (data/thesis/*.csv), the command whose JSON it checks
// (theory or simulate), the case settings shared by all rows, and for each
// column the JSON quantity and the tolerance with its reason; exceptions
// widen a tolerance for named rows, with their own reason. Each CSV row
// sets its own case keys in columns named "set:<key>".
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "validation/check.h"

namespace coscad {

struct TableResult {
  std::string id;     // "T6.3"
  std::string title;  // the thesis's caption
  std::string suite;
  std::string spec_file;
  std::vector<CheckResult> checks;
  // Seconds the table's own work took (its runs not already made by an
  // earlier table); a table whose runs another table made first costs
  // little. Negative: not measured.
  double seconds = -1.0;
};

// Runs every table spec in `data_dir`/validation whose suite is in `suites`
// (all when empty). `progress` (may be empty) is told each table as it
// starts. Throws InputError for a malformed spec or table.
std::vector<TableResult> run_table_suites(const std::string& data_dir,
                                          const std::vector<std::string>& suites,
                                          const std::function<void(const std::string&)>& progress);

// The data folder: engine/resources.h data_dir() (installed share/coscad,
// the source tree's data/, or COSCAD_DATA_DIR).
std::string default_data_dir();

}  // namespace coscad
