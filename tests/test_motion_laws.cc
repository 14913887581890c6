// Motion laws: boundary values, peak coefficients, continuity and
// derivatives, generic over every registered law (house style: a new law
// joins the registry and inherits these tests).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "reference/input_error.h"
#include "reference/motion/closed_forms.h"
#include "reference/motion/motion_law.h"

using namespace coscad;

namespace {

// Peak coefficients as printed in cam design handbooks (Chen 1982,
// Rothbart 2004) to 4-5 figures: a printed figure is good to 5e-5 relative.
constexpr double kPrintedCoefficientRtol = 5e-5;
// Table 6.1a prints Ca relative to parabolic's 4 to two decimals.
constexpr double kTable61aAtol = 0.005 + 1e-12;
// Exact boundary identities hold to rounding of a few operations.
constexpr double kBoundaryAtol = 1e-13;
// 4th-order central differences at h = 1e-3: truncation ~h^4 f^(5) ~ 1e-9
// for the steepest law (2 pi)^5; rounding ~eps/h ~ 1e-13.
constexpr double kFiniteDifferenceAtol = 1e-7;
constexpr double kFdStep = 1e-3;

struct Peak {
  double ca, cv, relative_to_parabolic;
};

// Ca, Cv (handbooks) and Table 6.1a's relative maximum of each thesis law.
const std::map<std::string, Peak> kPeaks = {
    {"parabolic", {4.0, 2.0, 1.00}},
    {"simple_harmonic", {std::numbers::pi * std::numbers::pi / 2.0, std::numbers::pi / 2.0, 1.23}},
    {"cycloidal", {2.0 * std::numbers::pi, 2.0, 1.57}},
    {"modified_trapezoidal", {4.8881, 2.0, 1.22}},
    {"polynomial_345", {5.7735, 1.875, 1.44}},
    {"polynomial_4567", {7.5132, 2.1875, 1.88}},
    {"modified_sine", {5.5280, 1.7596, 1.38}},
};

// Points where a law's acceleration (or jerk) may jump by design.
bool near_break(const std::string& law, double u) {
  const double breaks[] = {0.125, 0.375, 0.5, 0.625, 0.875};
  for (double b : breaks) {
    if (std::abs(u - b) < 3.0 * kFdStep && (law == "parabolic" || law == "modified_trapezoidal" ||
                                            law == "modified_sine"))
      return true;
  }
  return false;
}

template <class F>
double central_difference(F f, double u) {
  const double h = kFdStep;
  return (f(u - 2 * h) - 8 * f(u - h) + 8 * f(u + h) - f(u + 2 * h)) / (12 * h);
}

}  // namespace

TEST_CASE("every thesis law starts at 0 and ends at 1 at rest", "[motion]") {
  for (std::string_view name : thesis_motion_names()) {
    INFO(name);
    const MotionLawPtr law = make_motion_law(name);
    CHECK(std::abs(law->at(0.0).s) <= kBoundaryAtol);
    CHECK(std::abs(law->at(1.0).s - 1.0) <= kBoundaryAtol);
    CHECK(std::abs(law->at(0.0).v) <= kBoundaryAtol);
    CHECK(std::abs(law->at(1.0).v) <= kBoundaryAtol);
  }
}

TEST_CASE("laws without an acceleration step start and end with zero acceleration", "[motion]") {
  for (const char* name : {"cycloidal", "modified_trapezoidal", "polynomial_345", "polynomial_4567",
                           "modified_sine"}) {
    INFO(name);
    const MotionLawPtr law = make_motion_law(name);
    CHECK(std::abs(law->at(0.0).a) <= kBoundaryAtol);
    CHECK(std::abs(law->at(1.0).a) <= kBoundaryAtol);
  }
}

TEST_CASE("peak velocity and acceleration coefficients match the handbooks and Table 6.1a", "[motion]") {
  for (std::string_view name : thesis_motion_names()) {
    INFO(name);
    const MotionLawPtr law = make_motion_law(name);
    const Peak& expected = kPeaks.at(std::string(name));
    double ca = 0.0, cv = 0.0;
    // Golden-section refinement is not needed: a 1e-6 grid puts the sampled
    // maximum within ~1e-12 relative of the true one for these smooth peaks.
    const int n = 1000000;
    for (int k = 0; k <= n; ++k) {
      const MotionValues m = law->at(static_cast<double>(k) / n);
      ca = std::max(ca, std::abs(m.a));
      cv = std::max(cv, std::abs(m.v));
    }
    CHECK(ca == Approx(expected.ca).epsilon(kPrintedCoefficientRtol));
    CHECK(cv == Approx(expected.cv).epsilon(kPrintedCoefficientRtol));
    CHECK(std::abs(ca / 4.0 - expected.relative_to_parabolic) <= kTable61aAtol);
  }
}

TEST_CASE("derivatives agree with finite differences of the next lower one", "[motion]") {
  for (std::string_view name : motion_law_names()) {
    if (name == "user_polynomial") continue;  // covered below with coefficients
    INFO(name);
    const MotionLawPtr law = make_motion_law(name);
    for (int k = 1; k < 100; ++k) {
      const double u = k / 100.0 + 0.0031;  // off the piece boundaries
      if (near_break(std::string(name), u) || u > 1.0 - 3 * kFdStep) continue;
      INFO("u = " << u);
      const MotionValues m = law->at(u);
      const double scale = 1.0 + std::abs(m.j);
      CHECK(std::abs(central_difference([&](double x) { return law->at(x).s; }, u) - m.v) <=
            kFiniteDifferenceAtol * scale);
      CHECK(std::abs(central_difference([&](double x) { return law->at(x).v; }, u) - m.a) <=
            kFiniteDifferenceAtol * scale);
      CHECK(std::abs(central_difference([&](double x) { return law->at(x).a; }, u) - m.j) <=
            kFiniteDifferenceAtol * (1.0 + std::pow(2.0 * std::numbers::pi, 4)));
    }
  }
}

TEST_CASE("piecewise laws are continuous in s and v and a at their joints", "[motion]") {
  // Left and right limits 1e-12 apart differ by at most the slope times
  // 1e-12 plus rounding.
  constexpr double kJointAtol = 1e-9;
  for (const char* name : {"modified_trapezoidal", "modified_sine"}) {
    const MotionLawPtr law = make_motion_law(name);
    for (double b : {0.125, 0.375, 0.625, 0.875}) {
      INFO(name << " at u = " << b);
      const MotionValues l = law->at(b - 1e-12), r = law->at(b + 1e-12);
      CHECK(std::abs(l.s - r.s) <= kJointAtol);
      CHECK(std::abs(l.v - r.v) <= kJointAtol);
      CHECK(std::abs(l.a - r.a) <= kJointAtol);
    }
  }
}

TEST_CASE("parabolic and simple harmonic have their acceleration steps", "[motion]") {
  const MotionLawPtr p = make_motion_law("parabolic");
  CHECK(p->at(0.5 - 1e-9).a == 4.0);
  CHECK(p->at(0.5).a == -4.0);
  const MotionLawPtr sh = make_motion_law("simple_harmonic");
  CHECK(sh->at(0.0).a == Approx(std::numbers::pi * std::numbers::pi / 2.0));
}

TEST_CASE("a user polynomial with the 3-4-5 coefficients is the 3-4-5 law", "[motion]") {
  constexpr double kSameLawAtol = 1e-12;  // same polynomial, same Horner sums
  const double c[] = {0, 0, 0, 10, -15, 6};
  const MotionLawPtr user = make_motion_law("user_polynomial", c);
  const MotionLawPtr ref = make_motion_law("polynomial_345");
  for (int k = 0; k <= 20; ++k) {
    const double u = k / 20.0;
    CHECK(std::abs(user->at(u).s - ref->at(u).s) <= kSameLawAtol);
    CHECK(std::abs(user->at(u).a - ref->at(u).a) <= kSameLawAtol);
    CHECK(std::abs(user->at(u).j - ref->at(u).j) <= kSameLawAtol);
  }
}

TEST_CASE("the closed forms the cam program evaluates inline are the laws' own values, to the bit",
          "[motion]") {
  using Kind = ClosedForm::Kind;
  const std::map<std::string, Kind> expected = {
      {"parabolic", Kind::kNone},          {"simple_harmonic", Kind::kSimpleHarmonic},
      {"cycloidal", Kind::kCycloidal},     {"modified_trapezoidal", Kind::kNone},
      {"polynomial_345", Kind::kPolynomial}, {"polynomial_4567", Kind::kPolynomial},
      {"modified_sine", Kind::kNone},      {"user_polynomial", Kind::kPolynomial}};
  const std::vector<double> user_c = {0.0, 0.5, 1.5, -1.0};
  for (std::string_view name : motion_law_names()) {
    INFO(name);
    const MotionLawPtr law = name == "user_polynomial" ? make_motion_law(name, user_c)
                                                        : make_motion_law(name);
    const ClosedForm form = law->closed_form();
    REQUIRE(expected.count(std::string(name)) == 1);
    CHECK(form.kind == expected.at(std::string(name)));
    if (form.kind == Kind::kNone) continue;
    if (form.kind == Kind::kPolynomial) CHECK(form.coefficients.size() >= 2);
    for (int i = 0; i <= 1000; ++i) {
      const double u = i / 1000.0;
      const MotionValues a = law->at(u), b = motion::law_values(form, *law, u);
      CHECK(a.s == b.s);
      CHECK(a.v == b.v);
      CHECK(a.a == b.a);
      CHECK(a.j == b.j);
    }
  }
}

TEST_CASE("bad motion names and polynomial coefficients are rejected with the value", "[motion][input]") {
  REQUIRE_THROWS_WITH(make_motion_law("cubic"),
                      Catch::Contains("motion: expected one of parabolic") && Catch::Contains("got 'cubic'"));
  const double not_closed[] = {0, 0, 3, -1.5};
  REQUIRE_THROWS_WITH(make_motion_law("user_polynomial", not_closed),
                      Catch::Contains("program.polynomial_coefficients: expected s(1) = sum c_k = 1") &&
                          Catch::Contains("got sum c_k = 1.5"));
  const double offset[] = {0.1, 0.9};
  REQUIRE_THROWS_WITH(make_motion_law("user_polynomial", offset), Catch::Contains("got c0 = 0.1"));
  REQUIRE_THROWS_AS(make_motion_law("user_polynomial", {}), InputError);
}
