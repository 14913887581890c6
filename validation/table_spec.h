// The table specs of data/validation/*.toml and the transcribed thesis
// tables they check, as read by the table suites (validation/table_suite.h)
// and by the joint suite (validation/joint_suite.h), which reuses the
// statistical specs' rows and columns. Internal to validation/.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "validation/check.h"

namespace coscad {


// How a column is compared:
//  value   |computed - thesis| within the tolerance
//  band    the thesis value (one random draw) inside the Monte Carlo
//          [p2.5, p97.5] band; its percentile among the realisations is shown
//  median  the Monte Carlo median within the tolerance of the thesis value
//  just_above  ref < computed <= ref + max(atol, rtol |ref|) (the thesis's
//              "just above N rpm")
//  in_band     the thesis value inside a computed {p2.5, p97.5} object
// Outside, a check fails unless an exception of the spec explains it. An
// exception that is no longer needed is itself a failing check: one that
// matches no value (a misspelt row or column), or one that only explains and
// every value it covers now passes (it would hide a later regression).
struct ColumnCheck {
  std::string column;
  std::string quantity;
  Tolerance tolerance;
  std::string provenance;  // empty: the spec's
  std::string kind = "value";
};

struct Exception {
  std::vector<std::string> rows;
  std::vector<std::string> columns;  // empty: every column
  Tolerance tolerance;
  std::string explanation;  // for a value outside its band
};

struct TableSpec {
  std::string file;  // the spec's own path
  std::string id, title, suite, command, table, provenance;
  // A table the model cannot reproduce (its input data is not available):
  // every check is shown, none counts as passed or failed.
  std::string not_reproducible;
  std::vector<std::string> settings;
  std::size_t samples = 0;  // montecarlo only
  std::uint64_t seed = 1;
  std::vector<ColumnCheck> checks;
  std::vector<Exception> exceptions;
};

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

// Reads a spec; throws InputError naming the file for a malformed one.
TableSpec read_spec(const std::filesystem::path& path);
// Reads a transcribed table ('#' lines are comments, the first other line
// the header); throws InputError for a missing file or a ragged row.
Csv read_csv(const std::string& path);
// The case settings of one row: the spec's, then the row's "set:" columns.
std::vector<std::string> row_settings(const TableSpec& spec, const Csv& csv, const std::vector<std::string>& row);
// The index of a named column; throws InputError naming the table if absent.
std::size_t column_index(const TableSpec& spec, const Csv& csv, const std::string& name);

}  // namespace coscad
