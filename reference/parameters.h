// Parameters of the cam-follower system, SI units in every name. Defaults
// are the thesis's basic input data and dynamic system parameters
// (section 5.4; docs/model.md section 3); where the thesis is silent the
// default says so.
//
// This struct is immutable input: the model (cam_follower_system.h) derives
// everything else from it once, so one parameter set can run on many threads.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "reference/cam_program.h"

namespace coscad {

struct CamParameters {
  double base_circle_diameter_m = 0.07620;  // 2 R_b
  double roller_diameter_m = 0.01905;       // 2 R_r
  double thickness_m = 0.00635;             // l, also the contact length
  double offset_m = 0.0;                    // e (the thesis uses e = 0)
  // A warning, not a limit of the model: the usual design limit for a
  // translating roller follower (cam design texts), checked per stroke.
  double pressure_angle_limit_deg = 30.0;
  // Not given in the thesis; steel, which reproduces its M_c and I_c for the
  // cycloidal cam within 0.5 and 1.4 % (docs/model.md section 4.4, R12).
  double density_kg_per_m3 = 7850.0;
  // eta = (1 - nu^2)/E for both bodies (4.8; printed (1 - nu)/E), steel.
  double contact_eta_m2_per_N = 4.40e-12;
  // (4.9) replaces a negative (concave) or infinite R2 in its logarithms by
  // "a large positive number" without saying which; also the largest convex
  // radius used there. Not from the thesis: 1 m, a few times the largest
  // convex radius of the seven thesis cams, so that they never reach it.
  double contact_radius_cap_m = 1.0;
  // The allowable Hertz contact stress (docs/model.md section 12.2): a
  // warning where the contact stress exceeds it, not a limit of the model;
  // unset: no check.
  std::optional<double> contact_allowable_stress_Pa;
};

struct CamshaftParameters {
  double mass_kg = 4.668;                           // M_cs
  double inertia_kg_m2 = 0.000454;                  // I_cs
  double transverse_stiffness_N_per_m = 2.60e9;     // K_vs
  double transverse_damping_N_s_per_m = 752.9;      // C_vs
  double torsional_stiffness_N_m_per_rad = 2.26e4;  // K_sf
  double torsional_damping_N_m_s_per_rad = 0.01356; // C_sf
  double bearing_damping_N_m_s_per_rad = 0.113;     // C_b
};

struct FollowerParameters {
  double roller_mass_kg = 0.02276;         // M_r
  double mass_kg = 0.340;                  // M_f
  double stiffness_N_per_m = 1.751e8;      // K_f
  double damping_ratio = 0.10;             // zeta_f (4.13)
  double guide_a_m = 0.111125;             // A (Fig. 4.8)
  double guide_b_m = 0.0762;               // B (Fig. 4.8)
  double friction_coefficient = 0.08;      // C_cb (4.16)
  // F_w: the work load on the follower, positive opposing the lift (it
  // pushes the follower onto the cam). F_w(theta) = the segment's constant
  // (program.segment.N.work_load_N) where one is given, else work_load_N,
  // plus the work-load table at theta (periodic, linear between rows).
  double work_load_N = 0.0;
  std::vector<double> work_load_table_deg;  // its rows: cam angle [deg] ...
  std::vector<double> work_load_table_N;    // ... and load [N]
};

enum class SpringDampingSplit {
  stiffness_proportional,  // C_i = C_rs K_i / K_rs (default; docs/model.md section 4.6)
  uniform,                 // C_i = 4 C_rs, the same series equivalent C_rs
};

struct SpringParameters {
  double stiffness_N_per_m = 2.10e4;      // K_rs
  double mass_kg = 0.068;                 // M_rs
  double damping_ratio = 0.01;            // zeta_rs (4.14)
  double initial_compression_m = 0.0127;  // delta_rs (4.7)
  bool surge = true;                      // false: "IRS = 0", massless spring
  // IRS = 0 only: the share of M_rs carried on the follower. 0, the thesis's:
  // its Table 6.10 surge-minus-IRS=0 differences (+21.6 N rise max, -21.2 N
  // return min, ...) are the chain's own inertia, which a lumped M_rs/3
  // (a continuous spring's kinetic equivalent) would more than cancel.
  double irs0_lumped_mass_fraction = 0.0;
  SpringDampingSplit damping_split = SpringDampingSplit::stiffness_proportional;
};

struct CamFollowerParameters {
  double speed_rpm = 1500.0;  // drive speed omega
  ProgramSpec program;        // default set by default_program()
  CamParameters cam;
  CamshaftParameters camshaft;
  FollowerParameters follower;
  SpringParameters spring;
};

// The thesis's basic program: cycloidal D-R-D-R-D 0-30-150-210-330-360 deg,
// lift 0.0254 m (section 5.4).
ProgramSpec default_program();

// The thesis's basic input data (section 5.4).
CamFollowerParameters thesis_basic_parameters();

}  // namespace coscad
