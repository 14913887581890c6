#include "engine/csv_file.h"

#include <algorithm>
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

bool contains(const std::vector<std::string>& fields, char c) {
  return std::any_of(fields.begin(), fields.end(), [c](const std::string& f) { return f.find(c) != std::string::npos; });
}

bool only_digits(const std::string& field) {
  const std::size_t start = !field.empty() && field[0] == '-' ? 1 : 0;
  return field.size() > start &&
         std::all_of(field.begin() + static_cast<std::ptrdiff_t>(start), field.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

std::string joined(const std::vector<std::string>& fields) {
  std::string line;
  for (const std::string& f : fields) line += (line.empty() ? "" : ",") + f;
  return line;
}

}  // namespace

std::string line_form_hint(const std::vector<std::string>& fields, std::size_t expected_fields) {
  // A spreadsheet saving "CSV" in a locale with decimal commas separates
  // fields by ';' (Excel) or tabs; with ',' between fields, decimal commas
  // split each number in two.
  const char* const reads = "coscad reads ',' between fields and '.' in numbers";
  if (contains(fields, ';')) return std::string(" (the line is ';'-separated, with decimal commas?: ") + reads + ")";
  if (contains(fields, '\t')) return std::string(" (the line is tab-separated: ") + reads + ")";
  if (expected_fields > 0 && fields.size() > expected_fields && std::all_of(fields.begin(), fields.end(), only_digits)) {
    return std::string(" (decimal commas? '0,5' for 0.5: ") + reads + ")";
  }
  return "";
}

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
    if (n < 2) throw_input_error(at, fields_expected, std::to_string(n) + " field" + line_form_hint(row.fields));
    if (columns == 0) columns = n;
    if (n != columns) throw_input_error(at, std::to_string(columns) + " fields like the first data line", std::to_string(n));
    CsvLine line;
    line.line = row.line;
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = number(row.fields[i]);
      const std::string field = at + ": field " + std::to_string(i + 1);
      if (!x) throw_input_error(field, field_what(i) + " (a number)", "'" + row.fields[i] + "'" + line_form_hint(row.fields));
      if (!std::isfinite(*x)) throw_input_error(field, field_what(i) + " (finite)", format_number(*x));
      line.values.push_back(*x);
    }
    line.fields = std::move(row.fields);
    t.lines.push_back(std::move(line));
  }
  return t;
}

CsvColumns parse_named_columns(const std::string& text, const std::string& source,
                               const std::vector<std::vector<std::string>>& wanted,
                               const std::string& header_expected,
                               const std::function<std::string(std::size_t)>& field_what) {
  CsvColumns t;
  std::vector<CsvRow> rows = csv_rows(text);
  const bool has_header = !rows.empty() && !number(rows.front().fields.front());
  if (!has_header) {
    throw_input_error(at_line(source, rows.empty() ? 1 : rows.front().line), header_expected,
                      rows.empty() ? "no lines" : "no header" + line_form_hint(rows.front().fields));
  }
  const std::vector<std::string>& header = rows.front().fields;
  t.header = joined(header);
  t.header_line = rows.front().line;
  const std::string at_header = at_line(source, t.header_line);
  // The wanted columns first, in order; any further column is ignored.
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    const std::vector<std::string>& names = wanted[w];
    if (w >= header.size() || std::find(names.begin(), names.end(), header[w]) == names.end()) {
      throw_input_error(at_header, header_expected, "'" + t.header + "'" + line_form_hint(header));
    }
    t.names.push_back(header[w]);
  }
  for (std::size_t i = wanted.size(); i < header.size(); ++i) {
    const std::string field = at_header + ": field " + std::to_string(i + 1);
    if (header[i].empty()) throw_input_error(field, "a column name (a further column is ignored when named)", "''");
    for (std::size_t w = 0; w < wanted.size(); ++w) {
      const std::vector<std::string>& names = wanted[w];
      if (std::find(names.begin(), names.end(), header[i]) != names.end()) {
        std::string either;
        for (const std::string& n : names) either += (either.empty() ? "" : " or ") + n;
        throw_input_error(field, "a name other than " + either + " (field " + std::to_string(w + 1) + " is " +
                                     header[w] + ")",
                          "'" + header[i] + "'");
      }
    }
  }
  for (std::size_t r = 1; r < rows.size(); ++r) {
    CsvRow& row = rows[r];
    const std::string at = at_line(source, row.line);
    if (row.fields.size() != header.size()) {
      throw_input_error(at, std::to_string(header.size()) + " comma-separated fields like the header '" + t.header + "'",
                        std::to_string(row.fields.size()) + line_form_hint(row.fields, header.size()));
    }
    CsvLine line;
    line.line = row.line;
    for (std::size_t i = 0; i < wanted.size(); ++i) {
      const std::string field = at + ": field " + std::to_string(i + 1);
      const auto x = number(row.fields[i]);
      if (!x) {
        throw_input_error(field, field_what(i) + " (a number)",
                          "'" + row.fields[i] + "'" + line_form_hint(row.fields, header.size()));
      }
      if (!std::isfinite(*x)) throw_input_error(field, field_what(i) + " (finite)", format_number(*x));
      line.values.push_back(*x);
      line.fields.push_back(row.fields[i]);
    }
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
