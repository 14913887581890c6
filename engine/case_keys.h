// The public case keys (README "Case keys"): one registry used by case
// files and by --set, so both accept exactly the same names, units and
// ranges and reject everything else with the same message:
//   "<source>: <key>: expected <range and unit>, got <value>".
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/case.h"

namespace coscad {

// A value as it arrives from a case file or the command line.
using CaseValue = std::variant<double, bool, std::string, std::vector<double>>;

struct CaseKeyInfo {
  std::string key;          // dotted name, e.g. "follower.mass_kg"
  std::string description;  // expected type, range and unit
  std::string symbol;       // thesis symbol, for the README table
  std::string default_value;  // as a case file would spell it; how it is derived when it depends
};

// Every scalar key, in document order (segment keys are listed by
// segment_key_info()).
std::vector<CaseKeyInfo> case_key_info();
std::vector<CaseKeyInfo> segment_key_info();

// Applies one key. `source` prefixes messages ("case.toml", "--set").
// Throws InputError for an unknown key, a wrong type, or a value out of range.
void apply_case_value(Case& c, const std::string& key, const CaseValue& value,
                      const std::string& source);

// Applies one field of segment `index` (0-based; index == size appends).
void apply_segment_value(Case& c, std::size_t index, const std::string& field,
                         const CaseValue& value, const std::string& source);

// "key=value" from the command line; the value is parsed by the key's type
// (numbers strictly, booleans as true/false, lists as comma-separated
// numbers); segment fields as program.segment.N.field with N from 1.
void apply_assignment(Case& c, std::string_view assignment);

// True when `prefix` ("follower", "program") begins some case key: a table
// of that name may hold keys.
bool is_case_table(const std::string& prefix);

// Checks that need several keys (grid of the reported cycle, a program with
// segments, the solver's tolerance range); throws InputError.
void validate_case(const Case& c);

// Every key of a case (however it was filled: a file, --set, JSON, or C++)
// against the registry's ranges and choices, every segment's fields, then
// validate_case. The message is the one apply_case_value gives for the same
// value, without the source prefix: "<key>: expected <range>, got <value>".
void check_case(const Case& c);

// The closed choices by name, as case files spell them; an unknown name
// throws InputError ("solver.method: expected one of rk4 rk45 cvode dop853,
// got 'rk5'").
SolverMethod parse_solver_method(std::string_view name);
CvodeMethod parse_cvode_method(std::string_view name);
LiftErrorMode parse_lift_error_mode(std::string_view name);
Analysis parse_analysis(std::string_view name);
SegmentKind parse_segment_kind(std::string_view name);
std::string to_string(SolverMethod m);
std::string to_string(CvodeMethod m);
std::string to_string(LiftErrorMode m);
std::string to_string(Analysis a);

// The least relative tolerance a solver accepts (its Options::kLimits;
// 0 for RK4, which has none).
double solver_rtol_min(SolverMethod m);

// True for the keys whose values are paths of files (lift and work-load
// tables, inspection data; segment fields as "program.segment.table_file"):
// a relative one is taken from the folder of the case file that gives it,
// and from the current directory when --set (or a JSON object) gives it.
bool is_path_key(const std::string& key);

// True for the keys whose values are integers (cycles, seeds, columns): the
// JSON echo writes them as integers.
bool is_integer_key(const std::string& key);

// Resolved scalar values in document order, for the JSON echo of a case
// (unset optional numbers left out, and the keys a reduced model.kind does
// not read).
std::vector<std::pair<std::string, CaseValue>> resolved_case_values(const Case& c);

}  // namespace coscad
