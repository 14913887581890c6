// Tables as people have them (spreadsheet and CAD exports): a byte-order
// mark, further named columns, a closing 360 row, a lift event that crosses
// 0 deg (program.table_start_deg), and the exports that look right but are
// not (';' separators, decimal commas, metres under lift_mm, radians), which
// are refused naming the file, the line, the expected form and the value.
// Paths: a case file's relative to its folder, --set's to the current
// directory.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

#include "engine/case_file.h"
#include "engine/case_keys.h"
#include "engine/lift_table_file.h"
#include "engine/run.h"
#include "engine/setup.h"
#include "reference/cam_program.h"
#include "reference/input_error.h"

using namespace coscad;

namespace {
constexpr double kPi = std::numbers::pi;
namespace fs = std::filesystem;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A folder of its own under the temporary directory (named by the test and
// the process, so parallel runs do not share it), removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("coscad_table_inputs_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
};

// The thesis's basic program (D-R-D-R-D cycloidal, section 5.4) as a CAD
// export: cam angle every step_deg from `from_deg` (turned: the row at table
// angle a holds the lift at cam angle a + from_deg), lift in mm to three
// decimals (1 um), with a 360 row when asked. The rows hold the same lifts
// however the table is turned: each is the closed form at k step_deg.
std::string basic_cam_csv(double step_deg, int from_row, bool row_360 = false, const std::string& header =
                                                                                   "cam_angle_deg,lift_mm") {
  const CamProgram exact(default_program());
  const int n = static_cast<int>(std::lround(360.0 / step_deg));
  std::string text = "# the basic program, tabulated\n" + header + "\n";
  char line[96];
  for (int k = 0; k <= n; ++k) {
    if (k == n && !row_360) break;
    const int cam_row = (k + from_row) % n;
    const double lift_mm = exact.at(cam_row * step_deg * kPi / 180.0).s * 1e3;
    std::snprintf(line, sizeof line, "%.10g,%.3f\n", k * step_deg, lift_mm);
    text += line;
  }
  return text;
}

Case table_case(const std::string& path) {
  Case c;
  apply_assignment(c, "program.motion=table");
  apply_assignment(c, "program.table_file=" + path);
  return c;
}

void check_same_criteria(const Criteria& a, const Criteria& b, double rtol) {
  auto same = [rtol](double x, double y) { return std::abs(x - y) <= rtol * std::abs(y); };
  CHECK(same(a.rms_deviation_m_per_s2, b.rms_deviation_m_per_s2));
  CHECK(same(*a.contact_force_rise_max_N, *b.contact_force_rise_max_N));
  CHECK(same(*a.contact_force_rise_min_N, *b.contact_force_rise_min_N));
  CHECK(same(*a.contact_force_return_max_N, *b.contact_force_return_max_N));
  CHECK(same(*a.contact_force_return_min_N, *b.contact_force_return_min_N));
  CHECK(same(*a.cam_torque_rise_max_N_m, *b.cam_torque_rise_max_N_m));
  CHECK(same(*a.cam_torque_return_min_N_m, *b.cam_torque_return_min_N_m));
  CHECK(same(a.speed_variation_pct, b.speed_variation_pct));
}
}  // namespace

TEST_CASE("a byte-order mark and further named columns leave a table as it is", "[table][input]") {
  const std::string plain = basic_cam_csv(1.0, 0);
  const LiftTable a = parse_lift_table_text(plain, "t.csv");
  // Excel's "CSV UTF-8" starts with EF BB BF.
  const LiftTable b = parse_lift_table_text("\xEF\xBB\xBF" + plain, "t.csv");
  // A CAD export with velocity and acceleration columns after the lift.
  std::string wide;
  for (std::size_t p = 0, e; p < plain.size(); p = e + 1) {
    e = plain.find('\n', p);
    const std::string line = plain.substr(p, e - p);
    wide += line + (line[0] == '#' ? "" : line[0] == 'c' ? ",velocity_mm_per_deg,note" : ",0.5,x") + "\n";
  }
  const LiftTable c = parse_lift_table_text(wide, "t.csv");
  for (const LiftTable* t : {&b, &c}) {
    CHECK(t->angle_deg == a.angle_deg);
    CHECK(t->lift_m == a.lift_m);
    CHECK(t->line == a.line);
    CHECK(t->detected_rounding_m == a.detected_rounding_m);
  }
  // A further column must be named, and not a second lift.
  CHECK(message_of([] { parse_lift_table_text("cam_angle_deg,lift_mm,\n0,0,1\n", "t.csv"); }) ==
        "t.csv:1: field 3: expected a column name (a further column is ignored when named), got ''");
  CHECK(message_of([] { parse_lift_table_text("cam_angle_deg,lift_mm,lift_m\n0,0,0\n", "t.csv"); }) ==
        "t.csv:1: field 3: expected a name other than lift_m or lift_mm (field 2 is lift_mm), got 'lift_m'");
  CHECK(message_of([] { parse_lift_table_text("cam_angle_deg,lift_mm,v\n0,0\n", "t.csv"); }) ==
        "t.csv:2: expected 3 comma-separated fields like the header 'cam_angle_deg,lift_mm,v', got 2");
}

TEST_CASE("a byte-order mark runs end to end as the same table without it", "[table][input]") {
  const TempDir dir("bom");
  const std::string plain = basic_cam_csv(1.0, 0);
  const Setup a = resolve(table_case(dir.write("plain.csv", plain)));
  const Setup b = resolve(table_case(dir.write("bom.csv", "\xEF\xBB\xBF" + plain)));
  for (int k = 0; k < 360; ++k) {
    const double theta = (k + 0.25) * kPi / 180.0;
    CHECK(a.program->at(theta).s == b.program->at(theta).s);
    CHECK(a.program->at(theta).d2s == b.program->at(theta).d2s);
  }
}

TEST_CASE("exports that look right but are not are refused with a hint", "[table][input]") {
  auto lift = [](const std::string& text) { return message_of([&] { parse_lift_table_text(text, "t.csv"); }); };
  // A decimal-comma locale: ';' between fields.
  CHECK(lift("cam_angle_deg;lift_mm\n0;0,000\n") ==
        "t.csv:1: expected a header line 'cam_angle_deg,lift_m' or 'cam_angle_deg,lift_mm', got "
        "'cam_angle_deg;lift_mm' (the line is ';'-separated, with decimal commas?: coscad reads ',' between fields "
        "and '.' in numbers)");
  CHECK(lift("cam_angle_deg,lift_mm\n0;0,000\n") ==
        "t.csv:2: field 1: expected a cam angle in deg (a number), got '0;0' (the line is ';'-separated, with decimal "
        "commas?: coscad reads ',' between fields and '.' in numbers)");
  // Decimal commas with ',' between fields: each number in two.
  CHECK(lift("cam_angle_deg,lift_mm\n0,5,0,000\n") ==
        "t.csv:2: expected 2 comma-separated fields like the header 'cam_angle_deg,lift_mm', got 4 (decimal commas? "
        "'0,5' for 0.5: coscad reads ',' between fields and '.' in numbers)");
  CHECK(lift("cam_angle_deg,lift_mm\n0.5\t0.000\n") ==
        "t.csv:2: expected 2 comma-separated fields like the header 'cam_angle_deg,lift_mm', got 1 (the line is "
        "tab-separated: coscad reads ',' between fields and '.' in numbers)");
  // Metres under lift_mm: the thesis's 25.4 mm written as 0.0254.
  std::string metres = "cam_angle_deg,lift_mm\n";
  const CamProgram exact(default_program());
  for (int k = 0; k < 360; ++k) metres += std::to_string(k) + "," + format_number(exact.at(k * kPi / 180.0).s) + "\n";
  CHECK(lift(metres) ==
        "t.csv:152: field 2: expected lifts in mm under the header lift_mm, the largest at least 0.1 mm, got lift "
        "values 0 to 0.0254 under lift_mm: these look like metres (write the header lift_m, or the lifts in mm)");
  // The same numbers under lift_m are a cam, and a dwell table of zeros
  // under lift_mm has no lift to judge.
  CHECK(lift("cam_angle_deg,lift_m" + metres.substr(metres.find('\n'))) == "(no error)");
  CHECK(lift("cam_angle_deg,lift_mm\n0,0.000\n1,0.000\n") == "(no error)");
  // Radians under cam_angle_deg, for a whole-cam table.
  const TempDir dir("radians");
  std::string radians = "cam_angle_deg,lift_mm\n";
  for (int k = 0; k < 360; ++k) {
    radians += format_number(std::round(k * kPi / 180.0 * 1e6) / 1e6) + "," +
               format_number(std::round(exact.at(k * kPi / 180.0).s * 1e6) / 1e3) + "\n";
  }
  const std::string path = dir.write("rad.csv", radians);
  CHECK(message_of([&] { resolve(table_case(path)); }) ==
        path + ":361: field 1: expected cam angles in deg covering 0-360 under the header cam_angle_deg, got angles "
               "0 to 6.265732: these look like radians (write degrees)");
}

TEST_CASE("a work-load table takes a closing 360 row equal to its first and further named columns",
          "[table][input][work_load]") {
  const std::string rows = "0,10.0\n90,20\n180,30\n270,20\n";
  const WorkLoadTable a = parse_work_load_text("cam_angle_deg,work_load_N\n" + rows, "w.csv");
  const WorkLoadTable b = parse_work_load_text("cam_angle_deg,work_load_N\n" + rows + "360,10\n", "w.csv");
  const WorkLoadTable c = parse_work_load_text(
      "\xEF\xBB\xBF" "cam_angle_deg,work_load_N,comment\n0,10,a\n90,20,b\n180,30,c\n270,20,d\n360,10.00,a\n", "w.csv");
  for (const WorkLoadTable* t : {&b, &c}) {
    CHECK(t->angle_deg == a.angle_deg);
    CHECK(t->load_N == a.load_N);
  }
  // Not the first again, or closing a table that does not start at 0.
  CHECK(message_of([&] { parse_work_load_text("cam_angle_deg,work_load_N\n" + rows + "360,12\n", "w.csv"); }) ==
        "w.csv:6: field 2: expected the work load of the 0 deg row, 10 N (a 360 deg row closes the turn: it repeats "
        "the first), got 12");
  CHECK(message_of([] { parse_work_load_text("cam_angle_deg,work_load_N\n10,1\n90,2\n360,1\n", "w.csv"); }) ==
        "w.csv:4: field 1: expected a cam angle in [0, 360) deg, or 360 closing a table that starts at 0 (the table "
        "repeats every turn), got 360");
  CHECK(message_of([] { parse_work_load_text("cam_angle_deg,work_load_N\n0,1\n360,1\n", "w.csv"); }) ==
        "w.csv: expected at least 2 rows of cam angle in [0, 360) deg and work load in N, got 1 rows");
}

TEST_CASE("program.table_start_deg turns a table whose lift event crosses 0 deg", "[table][input]") {
  // The same cam tabulated from its dwell at 0 deg, and from cam angle 54.5
  // deg on (mid-rise: the rise crosses the table's 0 deg). The table's 0 deg
  // is at cam angle 54.5: program.table_start_deg = 54.5.
  const TempDir dir("turn");
  const std::string direct = dir.write("direct.csv", basic_cam_csv(0.5, 0));
  const std::string crossing = dir.write("crossing.csv", basic_cam_csv(0.5, 109));  // 109 rows = 54.5 deg
  const std::string crossing_360 = dir.write("crossing_360.csv", basic_cam_csv(0.5, 109, true));
  Case d = table_case(direct);
  Case t = table_case(crossing);
  // Without the turn, the 0 deg row is mid-rise, off the base circle.
  CHECK_THROWS_WITH(resolve(t),
                    Catch::StartsWith(crossing + ":3: field 2: expected the lift at cam angle 0 on the base circle, 0 m "
                                                 "within ") &&
                        Catch::EndsWith(" m (a lift event that crosses 0 deg: set program.table_start_deg, the cam "
                                        "angle of the table's 0 deg, to put the base circle at cam angle 0), got 0.00131 m"));
  apply_assignment(t, "program.table_start_deg=54.5");
  Case t360 = table_case(crossing_360);
  apply_assignment(t360, "program.table_start_deg=54.5");
  // The turned rows are the direct table's, lines aside, to the bit: 0.5
  // deg steps are exact in binary, so the fit and the run are the same.
  const LiftTable rd = read_program_table(d), rt = read_program_table(t), rt360 = read_program_table(t360);
  CHECK(rt.angle_deg == rd.angle_deg);
  CHECK(rt.lift_m == rd.lift_m);
  CHECK(rt360.angle_deg == rd.angle_deg);
  CHECK(rt360.lift_m == rd.lift_m);
  CHECK(rt.line.front() == 3 + 611);  // the row at table angle 305.5 (line 3 is table angle 0)
  const SimulationResult a = simulate_case(d), b = simulate_case(t), c = simulate_case(t360);
  constexpr double kSameRtol = 0.0;  // the same rows give the same bits
  check_same_criteria(b.criteria, a.criteria, kSameRtol);
  check_same_criteria(c.criteria, a.criteria, kSameRtol);
  // With given segments (the fit per stretch, dwells held) as well.
  for (Case* x : {&d, &t}) {
    load_case_text(*x,
                   "[[program.segment]]\nkind = 'dwell'\nend_deg = 30\n[[program.segment]]\nkind = 'rise'\nend_deg = 150\n"
                   "[[program.segment]]\nkind = 'dwell'\nend_deg = 210\n[[program.segment]]\nkind = 'return'\nend_deg = 330\n"
                   "[[program.segment]]\nkind = 'dwell'\nend_deg = 360\n",
                   "segments.toml");
  }
  check_same_criteria(simulate_case(t).criteria, simulate_case(d).criteria, kSameRtol);
}

TEST_CASE("a turn by an angle inexact in binary gives the same cam within the fit's rounding", "[table][input]") {
  // 0.3 deg rows from cam angle 54.3 on (181 rows): the turned angles
  // (a + 54.3, less 360 past it) differ from the direct table's k 0.3 by the rounding
  // of the sums, about 1e-13 deg.
  const TempDir dir("turn_inexact");
  const Case d = table_case(dir.write("direct.csv", basic_cam_csv(0.3, 0)));
  Case t = table_case(dir.write("crossing.csv", basic_cam_csv(0.3, 181)));
  apply_assignment(t, "program.table_start_deg=54.3");
  const LiftTable rd = read_program_table(d), rt = read_program_table(t);
  REQUIRE(rt.angle_deg.size() == rd.angle_deg.size());
  constexpr double kAngleAtol = 1e-10;  // deg: the rounding of a + start - 360, with margin
  for (std::size_t k = 0; k < rd.angle_deg.size(); ++k) {
    CHECK(std::abs(rt.angle_deg[k] - rd.angle_deg[k]) <= kAngleAtol);
    CHECK(rt.lift_m[k] == rd.lift_m[k]);
  }
  const Setup a = resolve(d), b = resolve(t);
  // The fit moves with its knots: 1e-12 deg of knot is ~1e-17 m of lift at
  // the basic cam's 0.21 m/rad slope; the accelerations, of order 30 m/rad^2,
  // agree to the fit's own rounding.
  constexpr double kLiftAtol = 1e-12;    // m
  constexpr double kAccelRtol = 1e-7;    // of the largest acceleration
  double accel_max = 0.0;
  for (int k = 0; k < 3600; ++k) accel_max = std::max(accel_max, std::abs(a.program->at(k * kPi / 1800.0).d2s));
  for (int k = 0; k < 3600; ++k) {
    const double theta = (k + 0.37) * kPi / 1800.0;
    CHECK(std::abs(a.program->at(theta).s - b.program->at(theta).s) <= kLiftAtol);
    CHECK(std::abs(a.program->at(theta).d2s - b.program->at(theta).d2s) <= kAccelRtol * accel_max);
  }
  // The same segments found, at the same table angles.
  REQUIRE(a.program->segments().size() == b.program->segments().size());
  for (std::size_t i = 0; i < a.program->segments().size(); ++i) {
    CHECK(a.program->segments()[i].kind == b.program->segments()[i].kind);
    CHECK(std::abs(a.program->segments()[i].start_rad - b.program->segments()[i].start_rad) <= kAngleAtol);
  }
}

TEST_CASE("program.table_start_deg refuses a turn that lands no row on 0 deg and a table that does not close",
          "[table][input]") {
  const TempDir dir("turn_bad");
  Case t = table_case(dir.write("crossing.csv", basic_cam_csv(0.5, 109)));
  apply_assignment(t, "program.table_start_deg=54.25");
  CHECK(message_of([&] { read_program_table(t); }) ==
        "program.table_start_deg: expected a cam angle that puts a row of " + t.files.program_table +
            " at cam angle 0 (table angle 360 - program.table_start_deg = 305.75 deg a tabulated angle), got 54.25 "
            "(the table has no row at 305.75 deg)");
  // The wrap moves inside the cam when turned: the closure is checked first.
  std::string open = basic_cam_csv(0.5, 109, true);
  open = open.substr(0, open.rfind("360,")) + "360,1.000\n";
  Case o = table_case(dir.write("open.csv", open));
  apply_assignment(o, "program.table_start_deg=54.5");
  CHECK(message_of([&] { read_program_table(o); }) ==
        o.files.program_table + ":723: field 2: expected a whole-cam table that closes: the lift at 360 deg within "
                                "2e-06 m of the lift at 0 deg, 0.00131 m, got 0.001 m");
  CHECK_THROWS_WITH(apply_assignment(o, "program.table_start_deg=360"),
                    "--set: program.table_start_deg: expected a number in [0, 360) deg (the cam angle of the table's 0 "
                    "deg: a row at table angle a is at cam angle a + this, past 360 wrapped, so a table whose lift "
                    "event crosses 0 deg can start the cam on the base circle; 360 minus it must be a row's angle), got 360");
}

TEST_CASE("a base level near 0 passes and one far from it is refused at its 0 deg row", "[table][input]") {
  // The valve cam of data/cases raised by 2 um (within its 3 um level
  // tolerance: the program accepts it) and by 0.1 mm (no fit of 1 um rows
  // reaches 0 from there).
  std::ifstream in(std::string(COSCAD_DATA_DIR) + "/cases/valve_cam_0p5deg.csv");
  const std::string valve((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto raised = [&valve](double by_mm) {
    std::string out;
    char buf[64];
    for (std::size_t p = 0, e; p < valve.size(); p = e + 1) {
      e = valve.find('\n', p);
      const std::string line = valve.substr(p, e - p);
      const auto comma = line.find(',');
      if (line.empty() || line[0] == '#' || line[0] == 'c') {
        out += line + "\n";
        continue;
      }
      std::snprintf(buf, sizeof buf, "%.3f", std::stod(line.substr(comma + 1)) + by_mm);
      out += line.substr(0, comma + 1) + buf + "\n";
    }
    return out;
  };
  const TempDir dir("base");
  CHECK_NOTHROW(resolve(table_case(dir.write("up2um.csv", raised(0.002)))));
  const std::string far = dir.write("up100um.csv", raised(0.1));
  CHECK_THROWS_WITH(resolve(table_case(far)),
                    Catch::StartsWith(far + ":4: field 2: expected the lift at cam angle 0 on the base circle") &&
                        Catch::EndsWith("got 0.0001 m"));
}

TEST_CASE("a path in a case file is relative to its folder and a --set path to the current directory",
          "[case][input]") {
  const TempDir dir("paths");
  const std::string table = basic_cam_csv(1.0, 0);
  dir.write("cases/beside.csv", table);
  dir.write("here.csv", table);
  const std::string case_file = dir.write("cases/cam.toml", "[program]\nmotion = 'table'\ntable_file = 'beside.csv'\n");
  const fs::path before = fs::current_path();
  fs::current_path(dir.path);
  // From the case file: found beside it, wherever the program runs.
  Case c;
  load_case_file(c, "cases/cam.toml");
  CHECK(c.files.program_table == (fs::path("cases") / "beside.csv").string());
  const std::string from_file = message_of([&] { resolve(c); });
  // From --set: the current directory, not the case file's folder.
  Case s = c;
  apply_assignment(s, "program.table_file=here.csv");
  const std::string from_set = message_of([&] { resolve(s); });
  Case wrong = c;
  apply_assignment(wrong, "program.table_file=beside.csv");  // only beside the case file
  const std::string from_set_wrong = message_of([&] { resolve(wrong); });
  fs::current_path(before);
  CHECK(from_file == "(no error)");
  CHECK(from_set == "(no error)");
  CHECK(from_set_wrong ==
        "program.table_file 'beside.csv': expected a readable CSV file, got no such readable file");
  (void)case_file;
}
