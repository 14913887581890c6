// What the adaptive explicit Runge-Kutta integrators (RK45,
// solvers/rk45_integrator.h; DOP853, solvers/dop853_integrator.h) share, one
// job per header, after Boost.Odeint's layout:
//   solvers/rk_events.h          event functions, their concepts, locating and firing helpers
//   solvers/rk_stage_sums.h      RkStageSums: the tableau arithmetic
//   solvers/rk_trial_stages.h    ExplicitRkStages, ExplicitRkWork: the stages of a trial step
//   solvers/rk_controller.h      options, their checks, error norm, step-size controller,
//                                Hairer's starting step
//   solvers/rk_dense_output.h    RkDenseOutput: what every continuous extension shares
//   solvers/rk_messages.h        number and state formatting, the error messages
//   solvers/output_grid.h        uniform_grid
//   solvers/explicit_rk_driver.h ExplicitRkDriver: the step loop
// This header includes them all, for code that named it.
#pragma once

#include "solvers/explicit_rk_driver.h"
