// One resolved setup per case: the only way a case becomes a runnable model.
// resolve() checks every key and cross-key rule (check_case, the same
// messages as the case file and --set), reads every file the case names
// once, fits each lift table once (one CamProgram), builds the excitation
// (the machined lift, if any), checks the cam as it is cut, and builds the
// model. Every entry point goes through it: the CLI's verbs, the Python
// module, the C++ API (simulate_case, theory_case), Monte Carlo, sweep,
// jump-speed and the validation.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/case.h"
#include "reference/cam_geometry.h"
#include "reference/lift_error.h"

namespace coscad {

class CamFollowerSystem;      // reference/cam_follower_system.h
class ReducedFollowerSystem;  // reference/reduced_follower_system.h
struct InspectionTable;   // engine/inspection_file.h

// The lift that drives the model: the ideal program, or with
// manufacturing error the spline of section 4.5.3.
struct Excitation {
  std::shared_ptr<const LiftProfile> lift;  // null: the ideal program
  std::optional<double> max_rate_of_deviation_mm_per_deg;
  DiscreteLiftError knots;
};

// The cam as it is cut: the geometry of the machined lift when the case has
// lift error (its one realisation), else of the ideal program.
struct CamGeometryCheck {
  CamGeometryReport report;
  bool machined = false;
  std::vector<std::string> warnings;  // pressure angles over the limit
};

struct Setup {
  Case resolved;  // the case as given (paths, not rows), checked
  // The ideal program: the case's segments, or for a whole-cam table without
  // given segments the ones found in it; every table fitted once.
  std::shared_ptr<const CamProgram> program;
  // The program whose pressure angle and segments shape a simulated error
  // (lift_error.reference_motion): the program itself, or the same segments
  // under a law. Null without simulated error.
  std::shared_ptr<const CamProgram> error_shape;
  // What every seed of that simulated error shares (its knots' means and
  // sigmas, the cams' lift and slope there): a realisation draws only its
  // waviness and fits its spline. Null without simulated error.
  std::shared_ptr<const SimulatedLiftErrorPlan> error_plan;
  std::shared_ptr<const InspectionTable> inspection;  // lift_error.file, read once
  double table_row_spacing_deg = std::numeric_limits<double>::infinity();  // closest rows of its lift tables
  Excitation excitation;
  CamGeometryCheck cam;
  // The full model of the case's parameters (for model.kind one_mass and
  // two_mass without surge: the model the reduced one is a limit of, whose
  // program, lift, contact and work load it shares).
  std::shared_ptr<const CamFollowerSystem> system;
  // The reduced model for model.kind one_mass or two_mass (null for
  // seven_dof): what simulate() runs then.
  std::shared_ptr<const ReducedFollowerSystem> reduced;

  // What is cut and drives the model: the machined lift, or the program.
  const LiftProfile& machined_lift() const;
};

// Throws InputError (the message names the key, the expected range and
// unit, and the value) for any bad key, cross-key rule or file.
Setup resolve(const Case& c);

// The same setup with the lift-error realisation of another seed: the
// program, the error's shape and the inspection data are shared, the
// excitation, the cam check and the model are new (Monte Carlo, lift-error).
Setup with_lift_error_seed(const Setup& base, std::uint64_t seed);

// Throws UndercutError for a cam that cannot be cut (the dynamics and the
// studies refuse it; theory and profile report it).
void require_cuttable(const Setup& s);

}  // namespace coscad
