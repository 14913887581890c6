#include "engine/csv_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "reference/input_error.h"

namespace coscad {
namespace {

constexpr const char* kBlank = " \t\r";
constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

std::string trimmed(const std::string& field) {
  const auto b = field.find_first_not_of(kBlank);
  if (b == std::string::npos) return "";
  const auto e = field.find_last_not_of(kBlank);
  return field.substr(b, e - b + 1);
}

// A whole trimmed field as a number (std::from_chars: no leading '+', no
// hex, "inf" and "nan" read as such).
std::optional<double> number(const std::string& field) {
  if (field.empty()) return std::nullopt;
  double x = 0.0;
  auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), x);
  if (ec != std::errc() || ptr != field.data() + field.size()) return std::nullopt;
  return x;
}

std::string at_line(const std::string& source, int line) { return source + ":" + std::to_string(line); }

}  // namespace

std::vector<CsvRow> csv_rows(const std::string& text) {
  std::vector<CsvRow> rows;
  const bool bom = text.compare(0, kByteOrderMark.size(), kByteOrderMark) == 0;
  std::istringstream in(bom ? text.substr(kByteOrderMark.size()) : text);
  std::string line;
  int number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    if (line.find_first_not_of(kBlank) == std::string::npos || line[0] == '#') continue;
    CsvRow row;
    row.line = number_of_line;
    std::size_t begin = 0;
    for (std::size_t comma; (comma = line.find(',', begin)) != std::string::npos; begin = comma + 1) {
      row.fields.push_back(trimmed(line.substr(begin, comma - begin)));
    }
    row.fields.push_back(trimmed(line.substr(begin)));
    rows.push_back(std::move(row));
  }
  return rows;
}

CsvTable parse_csv_table(const std::string& text, const std::string& source) {
  CsvTable t;
  std::vector<CsvRow> rows = csv_rows(text);
  if (rows.empty()) return t;
  t.header = std::move(rows.front().fields);
  t.header_line = rows.front().line;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].fields.size() != t.header.size()) {
      throw_input_error(at_line(source, rows[i].line), std::to_string(t.header.size()) + " comma-separated fields",
                        std::to_string(rows[i].fields.size()));
    }
    t.rows.push_back(std::move(rows[i]));
  }
  return t;
}

CsvNumbers parse_numeric_csv(const std::string& text, const std::string& source,
                             const std::function<std::string(std::size_t)>& field_what,
                             const std::string& fields_expected) {
  CsvNumbers t;
  std::vector<CsvRow> rows = csv_rows(text);
  std::size_t first = 0;
  if (!rows.empty() && !number(rows.front().fields.front())) {  // one header line of names
    t.header = std::move(rows.front().fields);
    t.header_line = rows.front().line;
    first = 1;
  }
  std::size_t columns = 0;
  for (std::size_t r = first; r < rows.size(); ++r) {
    CsvRow& row = rows[r];
    const std::string at = at_line(source, row.line);
    const std::size_t n = row.fields.size();
    if (n < 2) throw_input_error(at, fields_expected, std::to_string(n) + " field");
    if (columns == 0) columns = n;
    if (n != columns) throw_input_error(at, std::to_string(columns) + " fields like the first data line", std::to_string(n));
    CsvLine line;
    line.line = row.line;
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = number(row.fields[i]);
      const std::string field = at + ": field " + std::to_string(i + 1);
      if (!x) throw_input_error(field, field_what(i) + " (a number)", "'" + row.fields[i] + "'");
      if (!std::isfinite(*x)) throw_input_error(field, field_what(i) + " (finite)", format_number(*x));
      line.values.push_back(*x);
    }
    line.fields = std::move(row.fields);
    t.lines.push_back(std::move(line));
  }
  return t;
}

std::string read_text_file(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(what + " '" + path + "'", "a readable CSV file", "no such readable file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace coscad
