// Contact compliance (4.8-4.11), preload (4.7), return spring (A.3, 4.14)
// and the closed forms of section 5.5.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "reference/cam_follower_system.h"
#include "reference/contact.h"
#include "reference/return_spring.h"
#include "reference/theoretical_characteristics.h"

using namespace coscad;

namespace {
const ContactSpec kThesisContact{0.009525, 0.00635, 4.40e-12, 1.0};
}

TEST_CASE("contact stiffness on the base circle is about 1.18e8 N/m", "[contact]") {
  // docs/model.md section 4.2: 1.18e8 N/m worked by hand, quoted to 3 figures.
  constexpr double kQuotedRtol = 0.005;
  CHECK(contact_stiffness(kThesisContact, 0.0381) == Approx(1.18e8).epsilon(kQuotedRtol));
}

TEST_CASE("contact stiffness falls as the cam flattens and is capped", "[contact]") {
  const double base = contact_stiffness(kThesisContact, 0.0381);
  const double flatter = contact_stiffness(kThesisContact, 0.2);
  const double cap = contact_stiffness(kThesisContact, kThesisContact.radius_cap_m);
  CHECK(flatter < base);
  CHECK(cap < flatter);
  // (4.9): a concave or infinite R2 takes the large positive value in the
  // logarithms; the effective radius R keeps the sign (the infinite one
  // gives R = R1, as does a radius far beyond the cap only in the limit).
  const double infinite = contact_stiffness(kThesisContact, std::numeric_limits<double>::infinity());
  const double huge = contact_stiffness(kThesisContact, 1e12);
  constexpr double kLimitRtol = 1e-9;  // R differs from R1 by R1/1e12
  CHECK(infinite == Approx(huge).epsilon(kLimitRtol));
  const double concave = contact_stiffness(kThesisContact, -0.05);
  CHECK(std::isfinite(concave));
  CHECK(concave > 0.0);
}

TEST_CASE("compliance from the pitch radius is 1/K_h of the profile radius to rounding", "[contact]") {
  // The right-hand side's form (one logarithm of rho_p) is an exact
  // rearrangement of (4.8)-(4.11) for a convex profile below the cap; other
  // profiles take (4.9) itself. Rounding of the two orders of operations:
  // a few ulp of the compliance.
  constexpr double kRoundingRtol = 1e-14;
  const ContactStiffness k(kThesisContact);
  const double r1 = kThesisContact.roller_radius_m;
  // Convex (fast form), near the cap, at and beyond the cap, concave, undercut, flat.
  for (double profile_m : {0.002, 0.0381, 0.2, 0.999, 1.0, 1.5, 40.0, -0.05, -0.5,
                           -0.5 * r1, std::numeric_limits<double>::infinity()}) {
    const double rho_p = profile_m + r1;
    INFO("profile radius " << profile_m << " m");
    CHECK(k.compliance_at_pitch_radius(rho_p) == Approx(1.0 / k(profile_m)).epsilon(kRoundingRtol));
  }
}

TEST_CASE("preload (4.7) and section 5.5's equivalent follower stiffness", "[contact]") {
  const CamFollowerSystem sys(thesis_basic_parameters());
  const DerivedProperties& d = sys.derived();
  // docs/model.md section 4.3: F_p = 266.6 N worked by hand; 4 figures.
  constexpr double kQuotedFourFigures = 5e-4;
  CHECK(d.preload_N == Approx(266.6).epsilon(kQuotedFourFigures));
  // Section 5.5: K_e = 0.706e8 N/m, omega_nf = 14410 rad/s (printed to 3
  // and 4 figures; 0.5 % allows for the thesis's unstated rounding of K_h
  // and K_e, as data/validation/section_5_5.toml).
  constexpr double kSection55Rtol = 0.005;
  const double kf = 1.751e8, kh = d.contact_stiffness_base_N_per_m;
  CHECK(2.10e4 + kf * kh / (kf + kh) == Approx(0.706e8).epsilon(kSection55Rtol));
  const NaturalFrequencies f = natural_frequencies(sys);
  CHECK(f.follower_rad_per_s == Approx(14410.0).epsilon(kSection55Rtol));
  // Torsional: 4492 rad/s with I_c = 0.00112 kg m^2; ours uses the computed
  // cam inertia (1.4 % above the thesis's 0.000664), still within 0.5 %.
  CHECK(f.torsional_rad_per_s == Approx(4492.0).epsilon(kSection55Rtol));
  // Spring: 250.1 Hz = 1571.0 rad/s (A.12 with M0 = M_rs/2).
  CHECK(f.spring_rad_per_s == Approx(1571.0).epsilon(kSection55Rtol));
}

TEST_CASE("three-mass spring chain (A.3) and its damping split (4.14)", "[spring]") {
  SpringParameters sp;
  const SpringChain c = make_spring_chain(sp);
  // Series stiffness of the four springs is K_rs: 5/16 + 3/16 + 3/16 + 5/16 = 1.
  constexpr double kExactFractionsRtol = 1e-15;
  double compliance = 0.0, damping_compliance = 0.0, mass = 0.0;
  for (int i = 0; i < 4; ++i) {
    compliance += 1.0 / c.stiffness_N_per_m[i];
    damping_compliance += 1.0 / c.damping_N_s_per_m[i];
  }
  for (double m : c.mass_kg) mass += m;
  CHECK(1.0 / compliance == Approx(sp.stiffness_N_per_m).epsilon(kExactFractionsRtol));
  CHECK(1.0 / damping_compliance == Approx(c.total_damping_N_s_per_m).epsilon(kExactFractionsRtol));
  // (4.14): C_rs = zeta 2 sqrt(2 K_rs M_rs).
  CHECK(c.total_damping_N_s_per_m ==
        Approx(0.01 * 2.0 * std::sqrt(2.0 * 2.1e4 * 0.068)).epsilon(kExactFractionsRtol));
  // The chain holds 8/15 + 4/9 + 8/15 of M0 = M_rs/2: 68/45 M0.
  CHECK(mass == Approx(68.0 / 45.0 * 0.034).epsilon(kExactFractionsRtol));
  sp.damping_split = SpringDampingSplit::uniform;
  const SpringChain u = make_spring_chain(sp);
  damping_compliance = 0.0;
  for (double d : u.damping_N_s_per_m) damping_compliance += 1.0 / d;
  CHECK(1.0 / damping_compliance == Approx(u.total_damping_N_s_per_m).epsilon(kExactFractionsRtol));
}

TEST_CASE("Hertz contact stress: the line-contact closed form, its limits and its scaling", "[contact]") {
  // docs/model.md section 12.2: p = sqrt(F / (2 eta pi l R)), 1/R = 1/R_r + 1/R_c.
  // On the base circle under the preload, worked by hand: R = 0.0381 *
  // 0.009525 / 0.047625 = 0.00762 m, 2 eta pi l R = 2 * 4.4e-12 * pi *
  // 0.00635 * 0.00762 = 1.33771e-15 m^2/N, p = sqrt(266.618 / 1.33771e-15)
  // = 4.46441e8 Pa (6 figures).
  constexpr double kHandRtol = 5e-6;
  CHECK(hertz_contact_stress_Pa(kThesisContact, 266.618, 0.0381) == Approx(4.46441e8).epsilon(kHandRtol));
  // The same as 2 F / (pi b l) with the half-width b = sqrt(4 F 2 eta R / (pi l)).
  constexpr double kRoundingRtol = 1e-14;
  const double r = 1.0 / (1.0 / 0.009525 + 1.0 / 0.05);
  const double b = std::sqrt(4.0 * 500.0 * 2.0 * 4.40e-12 * r / (std::numbers::pi * 0.00635));
  CHECK(hertz_contact_stress_Pa(kThesisContact, 500.0, 0.05) ==
        Approx(2.0 * 500.0 / (std::numbers::pi * b * 0.00635)).epsilon(kRoundingRtol));
  // It grows as sqrt(F); a flat (infinite R_c) leaves the roller alone;
  // a concave profile spreads the contact (R > R_r), a convex one narrows
  // it, less the flatter it is; no force, no stress;
  // the cap of (4.9) plays no part (a radius beyond it is not clamped).
  const double p1 = hertz_contact_stress_Pa(kThesisContact, 100.0, 0.0381);
  CHECK(hertz_contact_stress_Pa(kThesisContact, 400.0, 0.0381) == Approx(2.0 * p1).epsilon(kRoundingRtol));
  const double flat = hertz_contact_stress_Pa(kThesisContact, 100.0, std::numeric_limits<double>::infinity());
  CHECK(flat == Approx(std::sqrt(100.0 / (2.0 * 4.40e-12 * std::numbers::pi * 0.00635 * 0.009525)))
                    .epsilon(kRoundingRtol));
  CHECK(hertz_contact_stress_Pa(kThesisContact, 100.0, -0.05) < flat);
  CHECK(hertz_contact_stress_Pa(kThesisContact, 100.0, 5.0) > flat);  // convex: R < R_r
  CHECK(hertz_contact_stress_Pa(kThesisContact, 100.0, 5.0) > hertz_contact_stress_Pa(kThesisContact, 100.0, 50.0));
  CHECK(hertz_contact_stress_Pa(kThesisContact, 0.0, 0.0381) == 0.0);
  CHECK(hertz_contact_stress_Pa(kThesisContact, -5.0, 0.0381) == 0.0);
  // A concave profile tighter than the roller: no line contact.
  CHECK(std::isinf(hertz_contact_stress_Pa(kThesisContact, 100.0, -0.005)));
}
