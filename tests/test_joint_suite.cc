// The joint suite (validation/joint_suite.h): the distance, the nearest
// realisation and the leave-one-out percentile on made-up values, and one
// small family run end to end through the engine.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "validation/joint_suite.h"

using namespace coscad;

TEST_CASE("capped relative deviation and the joint distance", "[joint]") {
  CHECK(capped_relative_deviation(110.0, 100.0) == Approx(0.1));
  CHECK(capped_relative_deviation(-11.0, -10.0) == Approx(-0.1));  // sign of x - ref
  CHECK(capped_relative_deviation(500.0, 100.0) == 1.0);           // capped
  CHECK(capped_relative_deviation(0.0, 0.0) == 0.0);               // a jump against a jump
  CHECK(capped_relative_deviation(3.0, 0.0) == 1.0);
  CHECK(capped_relative_deviation(std::nan(""), 5.0) == 1.0);      // missing
  // 0.1^2 + 0.2^2 + 1
  CHECK(joint_distance({110.0, 80.0, 7.0}, {100.0, 100.0, 0.0}) == Approx(0.01 + 0.04 + 1.0));
}

TEST_CASE("the thesis among the realisations: nearest one and leave-one-out percentile", "[joint]") {
  // Realisations spread evenly in one value; pairs of two values each.
  std::vector<std::vector<double>> r;
  for (int k = 0; k < 40; ++k) r.push_back({100.0 + k, 200.0 - k});
  SECTION("a thesis equal to one realisation is nearest to it and no outlier") {
    const JointDistances d = joint_distances({117.0, 183.0}, r);
    CHECK(d.nearest == 17);
    CHECK(d.thesis_distance == 0.0);
    REQUIRE(d.leave_one_out.size() == 40);
    CHECK(d.percentile < 95.0);
  }
  SECTION("a thesis far from every realisation is an outlier") {
    const JointDistances d = joint_distances({300.0, 50.0}, r);
    CHECK(d.percentile == 100.0);
  }
  SECTION("the leave-one-out distance excludes the realisation itself") {
    const JointDistances d = joint_distances({117.0, 183.0}, r);
    for (double x : d.leave_one_out) CHECK(x > 0.0);
  }
}

TEST_CASE("a family runs its tables' cases over shared realisations", "[joint]") {
  // One statistical spec of two rows on the basic lift error, the second
  // row repeating the first's case (its values must count once), and a
  // family over it with 6 realisations.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "coscad_joint_family";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "validation" / "joint");
  std::filesystem::create_directories(dir / "thesis");
  std::ofstream(dir / "thesis" / "t.csv") << "# made up\nrow,label,set:speed_rpm,rise_max_N,rms\n"
                                           << "a,1500,1500,840.2,75.42\nb,1500 again,1500,840.2,75.42\n"
                                           << "c,1700,1700,967.0,121.98\n";
  std::ofstream(dir / "validation" / "t.toml")
      << "id = \"X\"\ntitle = \"t\"\nsuite = \"statistical\"\ncommand = \"montecarlo\"\nsamples = 6\n"
      << "table = \"../thesis/t.csv\"\nset = [\"lift_error.mode=simulated\"]\n"
      << "[[check]]\ncolumn = \"rise_max_N\"\nquantity = \"criteria.contact_force_N.rise_max\"\nkind = \"band\"\n"
      << "reason = \"r\"\n"
      << "[[check]]\ncolumn = \"rms\"\nquantity = \"criteria.rms_deviation_m_per_s2\"\nkind = \"band\"\nreason = \"r\"\n";
  std::ofstream(dir / "validation" / "joint" / "f.toml")
      << "id = \"J.f\"\ntitle = \"f\"\nwhy = \"w\"\nsamples = 6\nseed = 3\ntables = [\"t.toml\"]\n"
      << "[[figure]]\nname = \"g\"\ntitle = \"lift error\"\nkind = \"lift_error\"\nset = [\"lift_error.mode=simulated\"]\n";
  const std::vector<JointFamilyResult> families = run_joint_suite(dir.string(), 0, {});
  REQUIRE(families.size() == 1);
  const JointFamilyResult& f = families[0];
  CHECK(f.samples == 6);
  CHECK(f.cases == 2);
  REQUIRE(f.values.size() == 4);  // rows a and c; b repeats a
  CHECK(f.values[0].id == "X.a.rise_max_N");
  CHECK(f.values[0].also == "X.b.rise_max_N");
  CHECK(f.values[0].decimals == 1);
  CHECK(f.best_index < 6);
  CHECK(std::isfinite(f.thesis_distance));
  for (const JointValue& v : f.values) {
    // The best realisation's values are printed to the thesis's decimals.
    CHECK(std::abs(v.best * std::pow(10.0, v.decimals) - std::round(v.best * std::pow(10.0, v.decimals))) < 1e-6);
  }
  REQUIRE(f.figures.size() == 1);
  CHECK(f.figures[0].settings.back() == "lift_error.seed=" + std::to_string(f.best_seed));
  CHECK(f.check.passed == (f.percentile < 95.0));
  // --samples overrides the family's N.
  CHECK(run_joint_suite(dir.string(), 4, {})[0].samples == 4);
  std::filesystem::remove_all(dir);
}
