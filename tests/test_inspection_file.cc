// Inspection lift-error tables: good files, periodic closure, and every
// kind of malformed file with its line number.
#include <catch2/catch.hpp>

#include <numbers>

#include "engine/inspection_file.h"
#include "reference/input_error.h"

using namespace coscad;

namespace {
std::string message_of(const std::string& text) {
  try {
    parse_inspection_text(text, "errors.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST_CASE("a table with a header and any spacing and several columns", "[inspection]") {
  const InspectionTable t = parse_inspection_text(
      "# measured\ncam_angle_deg,cam_a,cam_b\n0,1e-6,2e-6\n90,0,0\n95.5,-1e-6,1e-6\n200,0,0\n355,0,0\n", "e.csv");
  REQUIRE(t.realisations_m.size() == 2);
  // Closed at 360 degrees with the 0-degree row.
  REQUIRE(t.angle_rad.size() == 6);
  CHECK(t.angle_rad.back() == 2.0 * std::numbers::pi);
  CHECK(t.realisations_m[1].back() == 2e-6);
}

TEST_CASE("malformed inspection tables are rejected with their line", "[inspection][input]") {
  CHECK(message_of("0,1e-6\n1,abc\n") == "errors.csv:2: field 2: expected a lift error in m (a number), got 'abc'");
  CHECK(message_of("0,1e-6\n1,nan\n") == "errors.csv:2: field 2: expected a lift error in m (finite), got nan");
  CHECK(message_of("0,1e-6\n2,0\n1,0\n") ==
        "errors.csv:3: field 1: expected a cam angle above 2 deg (angles increasing), got 1");
  CHECK(message_of("0,1e-6\n2,0\n2,0\n") ==
        "errors.csv:3: field 1: expected a cam angle above 2 deg (angles increasing), got 2");
  CHECK(message_of("5,1e-6\n") ==
        "errors.csv:1: field 1: expected the first cam angle 0 deg (the table covers 0-360 deg), got 5");
  CHECK(message_of("0,0\n100,0\n200,0\n300,0\n") ==
        "errors.csv: expected a last cam angle within 10 deg of 360 (the table covers 0-360 deg), got 300");
  CHECK(message_of("0,0\n100,0,1\n") == "errors.csv:2: expected 2 fields like the first data line, got 3");
  CHECK(message_of("0,0.0127\n") ==
        "errors.csv:1: field 2: expected a lift error in m with |e| <= 0.01 m (millimetres given?), got 0.0127");
  CHECK(message_of("0\n") == "errors.csv:1: expected cam angle (deg) and at least one lift error (m), "
                             "comma-separated, got 1 field");
  CHECK(message_of("0,0\n400,0\n") == "errors.csv:2: field 1: expected a cam angle in [0, 360] deg, got 400");
  CHECK(message_of("0,0\n359,0\n") == "errors.csv: expected at least 4 data lines covering 0-360 deg, got 2");
  REQUIRE_THROWS_WITH(read_inspection_file("/nonexistent.csv"),
                      "lift_error.file '/nonexistent.csv': expected a readable CSV file, got no such readable file");
}

TEST_CASE("the one CSV reader: byte-order mark, CRLF, trailing comma", "[inspection][input]") {
  const std::string rows = "0,1e-6\r\n90,0\r\n180,0\r\n355,0\r\n";
  // A UTF-8 byte-order mark before the first data line is not a header.
  CHECK(parse_inspection_text("\xEF\xBB\xBF" + rows, "e.csv").angle_rad.size() == 5);
  CHECK(parse_inspection_text("\xEF\xBB\xBF" "cam_angle_deg,e\r\n" + rows, "e.csv").angle_rad.size() == 5);
  // A field is quoted trimmed (no CR of a CRLF file in the message).
  CHECK(message_of("0,1e-6\r\n1,abc\r\n") == "errors.csv:2: field 2: expected a lift error in m (a number), got 'abc'");
  // A trailing comma is an empty last field, as anywhere else in the line.
  CHECK(message_of("0,1e-6,\n") == "errors.csv:1: field 3: expected a lift error in m (a number), got ''");
  const CsvTable t = parse_csv_table("\xEF\xBB\xBF# c\nrow,label\n\n  \na, b \r\nc,\n", "t.csv");
  CHECK(t.header == std::vector<std::string>{"row", "label"});
  REQUIRE(t.rows.size() == 2);
  CHECK(t.rows[0].line == 5);
  CHECK(t.rows[0].fields == std::vector<std::string>{"a", "b"});
  CHECK(t.rows[1].fields == std::vector<std::string>{"c", ""});
  CHECK_THROWS_WITH(parse_csv_table("row,label\na\n", "t.csv"), "t.csv:2: expected 2 comma-separated fields, got 1");
}
