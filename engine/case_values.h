// The values of case keys, for the key registry (case_keys.cc) alone: the
// value types and ranges, their description in messages ("a number in
// (0, 1000] kg"), the check of a value against them, the parsing of --set
// text, and the names of the closed choices (enums).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/case.h"
#include "engine/case_keys.h"
#include "reference/input_error.h"

namespace coscad::key_values {

enum class Type { number, integer, boolean, text, number_list };

struct Range {
  double lo, hi;
  bool lo_open, hi_open;
};

// "a number in (0, 1000] kg", "one of rk4 rk45 cvode dop853", ...
std::string describe(Type type, const std::string& unit, const Range& r, const std::vector<std::string>& choices);
// A value as messages show it: 1e-05, true, 'text', [0, 1].
std::string show(const CaseValue& v);
// "the number ", "the text ", ... (before show(), for a value of the wrong type).
std::string type_name(const CaseValue& v);
// Checks `value` against the definition and returns it converted; throws
// InputError "<where>: expected <describe()>, got <value>".
CaseValue checked(const std::string& where, Type type, const std::string& unit, const Range& r,
                  const std::vector<std::string>& choices, const CaseValue& value);
// A --set text as the key's type reads it (numbers strictly).
std::optional<double> parse_number(std::string_view text);
CaseValue parse_raw(Type type, const std::string& raw);
// Levenshtein distance, for "did you mean ...?".
std::size_t edit_distance(const std::string& a, const std::string& b);

// The closed choices: each enum's values and their names, in the order the
// messages list them.
template <class E>
using NameTable = std::vector<std::pair<E, std::string_view>>;

inline const NameTable<SolverMethod>& solver_method_names() {
  static const NameTable<SolverMethod> t = {{SolverMethod::rk4, "rk4"},
                                            {SolverMethod::rk45, "rk45"},
                                            {SolverMethod::cvode, "cvode"},
                                            {SolverMethod::dop853, "dop853"}};
  return t;
}
inline const NameTable<CvodeMethod>& cvode_method_names() {
  static const NameTable<CvodeMethod> t = {{CvodeMethod::bdf, "bdf"}, {CvodeMethod::adams, "adams"}};
  return t;
}
inline const NameTable<LiftErrorMode>& lift_error_mode_names() {
  static const NameTable<LiftErrorMode> t = {{LiftErrorMode::none, "none"},
                                             {LiftErrorMode::simulated, "simulated"},
                                             {LiftErrorMode::inspection, "inspection"},
                                             {LiftErrorMode::inspection_sampled, "inspection_sampled"},
                                             {LiftErrorMode::inspection_like, "inspection_like"}};
  return t;
}
inline const NameTable<ErrorCorrelation>& error_correlation_names() {
  static const NameTable<ErrorCorrelation> t = {{ErrorCorrelation::exponential, "exponential"},
                                                {ErrorCorrelation::squared_exponential, "squared_exponential"}};
  return t;
}
inline const NameTable<TableSpline>& table_spline_names() {
  static const NameTable<TableSpline> t = {{TableSpline::cubic, "cubic"}, {TableSpline::quintic, "quintic"}};
  return t;
}
inline const NameTable<Analysis>& analysis_names() {
  static const NameTable<Analysis> t = {{Analysis::dynamic, "dynamic"}, {Analysis::kinematic, "kinematic"}};
  return t;
}
inline const NameTable<SegmentKind>& segment_kind_names() {
  static const NameTable<SegmentKind> t = {
      {SegmentKind::dwell, "dwell"}, {SegmentKind::rise, "rise"}, {SegmentKind::return_, "return"}};
  return t;
}
inline const NameTable<SpringDampingSplit>& damping_split_names() {
  static const NameTable<SpringDampingSplit> t = {{SpringDampingSplit::stiffness_proportional, "stiffness_proportional"},
                                                  {SpringDampingSplit::uniform, "uniform"}};
  return t;
}
inline const NameTable<NormalGenerator>& generator_names() {
  static const NameTable<NormalGenerator> t = {{NormalGenerator::mt19937_64, "mt19937_64"},
                                               {NormalGenerator::twelve_uniform, "twelve_uniform"}};
  return t;
}

template <class E>
std::vector<std::string> names_of(const NameTable<E>& t) {
  std::vector<std::string> v;
  for (const auto& [value, name] : t) v.emplace_back(name);
  return v;
}

// An enum value's name; a value outside the enum (a cast in C++) reads as
// a text no choice matches, so the checks refuse it.
template <class E>
std::string name_of(const NameTable<E>& t, E e) {
  for (const auto& [value, name] : t) {
    if (value == e) return std::string(name);
  }
  return "(not a valid value: " + std::to_string(static_cast<long long>(e)) + ")";
}

template <class E>
E value_of(const NameTable<E>& t, const std::string& where, std::string_view text) {
  for (const auto& [value, name] : t) {
    if (name == text) return value;
  }
  throw_input_error(where, describe(Type::text, "", {}, names_of(t)), "'" + std::string(text) + "'");
}

}  // namespace coscad::key_values
