// Every validation suite, through the same data-driven checks `coscad
// validate` runs (data/validation/*.toml): each check must pass, or be a
// thesis value the spec explains it does not reproduce; each failure is
// named with its numbers. The counts pin the size of each suite, so a
// check silently dropped from the data fails here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "validation/table_suite.h"

using namespace coscad;

namespace {

struct Count {
  std::size_t passed = 0, explained = 0, total = 0;
};

Count run_suite(const std::string& suite) {
  Count n;
  for (const TableResult& t : run_table_suites(COSCAD_DATA_DIR, {suite}, {})) {
    for (const CheckResult& c : t.checks) {
      INFO(c.id << ": reference " << c.reference << " (" << c.provenance << "), computed " << c.computed
                << ", tolerance " << describe_tolerance(c.tolerance) << " (" << c.tolerance.reason << ")");
      CHECK((c.passed || c.explained));
      n.passed += c.passed;
      n.explained += c.explained;
      ++n.total;
    }
  }
  return n;
}

}  // namespace

TEST_CASE("thesis suite: the deterministic tables within their stated tolerances", "[validation][thesis]") {
  const Count n = run_suite("thesis");
  // Table 6.1: 7 x 4 values; 6.2: 7 x 3; 6.3: 7 x 7 plus 7 x 2 jump flags;
  // the two jump onsets; the flexible follower alone, 6.29: 4 x 3, 6.31:
  // 4 x 7; the ratings of Table 6.4: 7 x 5; and the inspection-data tables
  // 6.12-6.14 (7 x 3, 7 x 7, 7 x 5), shown but not reproducible.
  CHECK(n.total == 28 + 21 + 49 + 14 + 2 + 12 + 28 + 35 + 105);
  // Explained: the 105 inspection-data values and one near tie in Table 6.4.
  CHECK(n.explained == 105 + 2);
}

TEST_CASE("analytic suite: closed forms and A.12 against the eigensolver and the ringing", "[validation][analytic]") {
  const Count n = run_suite("analytic");
  // + the rigid-limit jump speeds (5), the residual vibrations (2) and the
  // spring modes beside the continuous spring's (3, shown, never counted).
  CHECK(n.total == 7 + 3 + 4 + 2 + 5 + 2 + 3);
  // The thesis's observed torsional 4710 rad/s (explained in ringing.toml)
  // and the three spring modes of spring_modes.toml.
  CHECK(n.explained <= 1 + 3);
}

TEST_CASE("solvers suite: cross-solver agreement and convergence orders and the step table", "[validation][solvers]") {
  const Count n = run_suite("solvers");
  // 7 motions x 3 solvers (RK45, CVODE, DOP853) x 10 criteria, plus
  // Parabolic's lift-off and re-contact angles for each; DOP853's trace
  // against RK45's and CVODE's (7 x 2); 3 convergence checks; 14 step-table
  // checks; + the analytic lift-off (RK45, CVODE) + the manufactured
  // solution (9 + DOP853's 3).
  CHECK(n.total == 7 * 3 * 10 + 6 + 7 * 2 + 3 + 14 + 2 + 12);
  CHECK(n.passed == n.total);
}

TEST_CASE("statistical suite: thesis draws against Monte Carlo bands", "[validation][statistical]") {
  const Count n = run_suite("statistical");
  // 6.5: 7 x 4; 6.6: 7 x 4; 6.7: 7 x 7; 6.18: 8 x 4; 6.19: 8 x 6; the
  // sensitivity tables 6.9, 6.10, 6.15, 6.16, 6.20-6.28, 6.30, 6.32; and the
  // ratings of Tables 6.8, 6.11 and 6.17 (3 x 35); Table 6.10's surge pair (7).
  CHECK(n.total == 28 + 28 + 49 + 32 + 48 + 477 + 105 + 7);
  // Each explained value carries its explanation in the spec; the count is
  // pinned so that a new one is a decision, not an accident.
  CHECK(n.explained == 64);
}

namespace {

// A data folder of one spec on `coscad theory` (the A.12 spring modes, which
// pass) with the given exception block; returns its checks.
std::vector<CheckResult> run_spec_with_exception(const std::string& name, const std::string& exception) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("coscad_exception_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "validation");
  std::filesystem::create_directories(dir / "analytic");
  std::ofstream(dir / "analytic" / "modes.csv") << "row,label,mode_1\n"
                                                  << "basic,basic data,@spring_modes_closed_form_rad_per_s.0\n";
  std::ofstream(dir / "validation" / "modes.toml")
      << "id = \"X\"\ntitle = \"t\"\nsuite = \"analytic\"\ncommand = \"theory\"\n"
      << "table = \"../analytic/modes.csv\"\nset = []\n\n"
      << "[[check]]\ncolumn = \"mode_1\"\nquantity = \"spring_modes_rad_per_s.0\"\nrtol = 1e-9\nreason = \"r\"\n\n"
      << exception;
  std::vector<CheckResult> out;
  for (const TableResult& t : run_table_suites(dir.string(), {"analytic"}, {})) {
    out.insert(out.end(), t.checks.begin(), t.checks.end());
  }
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace

TEST_CASE("an exception no value needs is a failing check", "[validation]") {
  SECTION("it explains a value that passes") {
    const auto checks = run_spec_with_exception(
        "stale", "[[exception]]\nrows = [\"basic\"]\ncolumns = [\"mode_1\"]\nexplanation = \"was off\"\n");
    REQUIRE(checks.size() == 2);
    CHECK(checks[0].passed);
    CHECK(checks[1].id == "X.exception.1");
    CHECK_FALSE(checks[1].passed);
    CHECK_FALSE(checks[1].explained);
    CHECK(checks[1].computed == "stale: all 1 values pass");
  }
  SECTION("it names a row the table does not have") {
    const auto checks = run_spec_with_exception(
        "misspelt", "[[exception]]\nrows = [\"basik\"]\ncolumns = [\"mode_1\"]\nexplanation = \"was off\"\n");
    REQUIRE(checks.size() == 2);
    CHECK(checks[1].computed == "matches no value");
    CHECK_FALSE(checks[1].passed);
  }
  SECTION("an exception with a tolerance of its own is in use where it matches") {
    const auto checks = run_spec_with_exception(
        "tolerance", "[[exception]]\nrows = [\"basic\"]\ncolumns = [\"mode_1\"]\nrtol = 1e-6\nreason = \"wider\"\n");
    REQUIRE(checks.size() == 1);
    CHECK(checks[0].passed);
    CHECK(checks[0].tolerance.reason == "wider");
  }
}

TEST_CASE("the surge-pair table is the difference of the two cycloidal lines of Table 6.10", "[validation]") {
  // data/thesis/table_6_10_surge_differences.csv is derived, not typed:
  // recompute it from the transcription so the two cannot drift apart.
  const auto rows = [](const std::string& name) {
    std::ifstream in(std::string(COSCAD_DATA_DIR) + "/thesis/" + name);
    std::vector<std::vector<std::string>> out;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
      out.push_back(cells);
    }
    return out;
  };
  const auto table = rows("table_6_10.csv");
  const auto pair = rows("table_6_10_surge_differences.csv");
  REQUIRE(pair.size() == 2);
  const auto column = [](const std::vector<std::string>& header, const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto row = [&](const std::string& id) {
    return *std::find_if(table.begin(), table.end(), [&](const auto& r) { return r[0] == id; });
  };
  const auto with_surge = row("cycloidal"), without = row("cycloidal_irs0");
  for (std::size_t i = 2; i < pair[0].size(); ++i) {
    const std::size_t j = column(table[0], pair[0][i]);
    REQUIRE(j < table[0].size());
    INFO(pair[0][i]);
    // Printed to 0.1: the difference is exact to rounding of that digit.
    CHECK(std::stod(pair[1][i]) == Approx(std::stod(with_surge[j]) - std::stod(without[j])).margin(1e-9));
  }
}
