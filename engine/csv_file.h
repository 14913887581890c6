// The project's one CSV reader: inspection lift-error tables, lift tables
// and work-load tables (the numeric layer, parse_numeric_csv) and the
// validation's transcribed thesis tables, which hold text too
// (parse_csv_table).
//
// The text: a UTF-8 byte-order mark at its start is dropped; blank lines
// (spaces, tabs and CR only) and lines whose first character is '#' are
// skipped; every other line is split at each comma (a trailing comma gives
// an empty last field), and each field is trimmed of spaces, tabs and CR
// (so CRLF files read as LF ones). Messages name the source and the line,
// "<source>:<line>: field <N>: expected <what>, got <value>", N from 1.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace coscad {

// One line of fields, with its line number in the text (from 1).
struct CsvRow {
  int line = 0;
  std::vector<std::string> fields;  // trimmed
};

// The rows of the text, comments and blank lines left out.
std::vector<CsvRow> csv_rows(const std::string& text);

// A table of text: the first row is the header naming the columns; every
// other row has as many fields, else InputError "<source>:<line>: expected
// <N> comma-separated fields, got <M>".
struct CsvTable {
  std::vector<std::string> header;
  int header_line = 0;  // 0: no rows at all
  std::vector<CsvRow> rows;
};
CsvTable parse_csv_table(const std::string& text, const std::string& source);

// The numeric layer: one optional header line of names (a first row whose
// first field is not a number), then rows of finite numbers, at least 2
// fields each and all with as many as the first. `field_what(i)` says what
// field i (0-based) holds, `fields_expected` what a line holds ("cam angle
// (deg) and at least one lift error (m), comma-separated").
struct CsvLine {
  int line = 0;
  std::vector<double> values;
  std::vector<std::string> fields;  // the text of each field, trimmed
};
struct CsvNumbers {
  std::vector<std::string> header;  // trimmed names; empty without a header line
  int header_line = 0;
  std::vector<CsvLine> lines;
};
CsvNumbers parse_numeric_csv(const std::string& text, const std::string& source,
                             const std::function<std::string(std::size_t)>& field_what,
                             const std::string& fields_expected);

// The named-column layer (lift and work-load tables): the first row is a
// header line naming the columns. The first columns are `wanted`'s, in
// order, each as one of the names it may go by ({"lift_m", "lift_mm"}),
// else InputError "<source>:<line>: expected <header_expected>, got
// '<header>'". A further column must have a name (not empty, not a wanted
// one again) and is ignored: its fields are not read. Each data line has as
// many fields as the header, and the wanted ones are finite numbers
// (`field_what(i)` says what column i holds). Each line's values and fields
// are the wanted columns'.
struct CsvColumns {
  std::vector<std::string> names;  // the name each wanted column goes by in the file
  std::string header;              // the header line as written, for messages
  int header_line = 0;
  std::vector<CsvLine> lines;
};
CsvColumns parse_named_columns(const std::string& text, const std::string& source,
                               const std::vector<std::vector<std::string>>& wanted,
                               const std::string& header_expected,
                               const std::function<std::string(std::size_t)>& field_what);

// Why a line may not read as comma-separated numbers: "" or a hint that
// starts with a space, " (the line is ';'-separated: ...)" or tab-separated,
// and with `expected_fields` > 0, decimal commas ("0,5" for 0.5: more
// fields than expected, each only digits).
std::string line_form_hint(const std::vector<std::string>& fields, std::size_t expected_fields = 0);

// The whole file; throws InputError "<what> '<path>': expected a readable
// CSV file, got no such readable file".
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace coscad
