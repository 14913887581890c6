#include "engine/case_values.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace coscad::key_values {

std::string describe(Type type, const std::string& unit, const Range& r,
                     const std::vector<std::string>& choices) {
  switch (type) {
    case Type::number:
    case Type::integer: {
      std::string s = type == Type::number ? "a number in " : "an integer in ";
      s += (r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) +
           (r.hi_open ? ")" : "]");
      if (!unit.empty()) s += " " + unit;
      return s;
    }
    case Type::boolean: return "true or false";
    case Type::text: {
      if (choices.empty()) return "a text (" + unit + ")";
      std::string s = "one of";
      for (const std::string& c : choices) s += " " + c;
      if (!unit.empty()) s += " (" + unit + ")";  // what the choices mean
      return s;
    }
    case Type::number_list: return "an array of finite numbers" + (unit.empty() ? "" : " " + unit);
  }
  return "";
}

std::string show(const CaseValue& v) {
  struct Visitor {
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "'" + s + "'"; }
    std::string operator()(const std::vector<double>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + format_number(l[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

std::string type_name(const CaseValue& v) {
  switch (v.index()) {
    case 0: return "the number ";
    case 1: return "the boolean ";
    case 2: return "the text ";
    default: return "the array ";
  }
}

// Checks `value` against the definition and returns it converted.
CaseValue checked(const std::string& where, Type type, const std::string& unit, const Range& r,
                  const std::vector<std::string>& choices, const CaseValue& value) {
  const std::string expected = describe(type, unit, r, choices);
  auto fail = [&](const std::string& got) { throw_input_error(where, expected, got); };
  switch (type) {
    case Type::number:
    case Type::integer: {
      if (!std::holds_alternative<double>(value)) fail(type_name(value) + show(value));
      const double x = std::get<double>(value);
      const bool in = std::isfinite(x) && (r.lo_open ? x > r.lo : x >= r.lo) &&
                      (r.hi_open ? x < r.hi : x <= r.hi);
      if (!in || (type == Type::integer && x != std::floor(x))) fail(format_number(x));
      return x;
    }
    case Type::boolean:
      if (!std::holds_alternative<bool>(value)) fail(type_name(value) + show(value));
      return value;
    case Type::text: {
      if (!std::holds_alternative<std::string>(value)) fail(type_name(value) + show(value));
      const std::string& s = std::get<std::string>(value);
      if (!choices.empty() && std::find(choices.begin(), choices.end(), s) == choices.end()) fail(show(value));
      return value;
    }
    case Type::number_list: {
      if (!std::holds_alternative<std::vector<double>>(value)) fail(type_name(value) + show(value));
      for (double x : std::get<std::vector<double>>(value)) {
        if (!std::isfinite(x)) fail(show(value));
      }
      return value;
    }
  }
  return value;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

std::optional<double> parse_number(std::string_view text) {
  double x = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, x);
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return x;
}

CaseValue parse_raw(Type type, const std::string& raw) {
  switch (type) {
    case Type::number:
    case Type::integer: {
      if (auto x = parse_number(raw)) return *x;
      return raw;  // reported as "the text '...'" by the type check
    }
    case Type::boolean:
      if (raw == "true") return true;
      if (raw == "false") return false;
      return raw;
    case Type::text: return raw;
    case Type::number_list: {
      // 0,0,10 or the TOML array [0, 0, 10] (spaces allowed around numbers).
      std::string text = raw;
      const auto b = text.find_first_not_of(" \t");
      const auto e = text.find_last_not_of(" \t");
      if (b != std::string::npos && text[b] == '[' && text[e] == ']') text = text.substr(b + 1, e - b - 1);
      std::vector<double> values;
      std::size_t start = 0;
      while (start <= text.size()) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        std::string_view item = std::string_view(text).substr(start, comma - start);
        while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
        while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
        auto x = parse_number(item);
        if (!x) return raw;
        values.push_back(*x);
        start = comma + 1;
      }
      return values;
    }
  }
  return raw;
}

}  // namespace coscad::key_values
