#include "solvers/cvode_integrator.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <limits>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace coscad {
namespace {

std::string number(double v) {
  char b[32];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

std::string state_text(const std::vector<double>& x) {
  std::string s = "[";
  for (std::size_t i = 0; i < x.size() && i < 14; ++i) s += (i ? ", " : "") + number(x[i]);
  return s + (x.size() > 14 ? ", ...]" : "]");
}

[[noreturn]] void bad_setting(const std::string& name, const std::string& rule, double value) {
  throw std::invalid_argument("CvodeIntegrator: " + name + " must be " + rule + ", got " + number(value));
}

// RAII owners of the SUNDIALS objects.
struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct MemoryDeleter {
  void operator()(void* m) const { CVodeFree(&m); }
};

struct UserData {
  const CvodeProblem* problem;
  std::string last_message;  // CVODE's own words for the last error
  std::size_t warnings = 0;
  std::vector<double> hold_until;  // per event: g_k reads hold_sign before this time
  std::vector<double> hold_sign;
  std::size_t jacobian_rhs = 0;  // rhs_frozen calls of the mode-frozen Jacobian
  void* cvode = nullptr;         // the CVODE memory (step size and error weights for the Jacobian)
};

// CVODE's messages go to the exception, not to stderr: an error's text is
// kept for the failure report, warnings are only counted.
void error_handler(int code, const char* module, const char* function, char* message, void* user) {
  auto* d = static_cast<UserData*>(user);
  if (code > 0) {
    ++d->warnings;
    return;
  }
  d->last_message = std::string(module) + "/" + function + ": " + message;
}

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const auto* d = static_cast<UserData*>(user);
  const std::size_t n = d->problem->size;
  d->problem->rhs(t, std::span<const double>(N_VGetArrayPointer(y), n),
                  std::span<double>(N_VGetArrayPointer(ydot), n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: CVODE retries smaller
  }
  return 0;
}

// The mode-frozen difference-quotient Jacobian (cvode_integrator.h).
int jacobian_callback(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void* user, N_Vector ewt,
                      N_Vector, N_Vector) {
  auto* d = static_cast<UserData*>(user);
  const CvodeProblem& p = *d->problem;
  const std::size_t n = p.size;
  if (CVodeGetErrWeights(d->cvode, ewt) < 0) return -1;
  sunrealtype h = 0.0;
  if (CVodeGetCurrentStep(d->cvode, &h) < 0) return -1;
  const std::span<const double> ys(N_VGetArrayPointer(y), n);
  p.freeze(t, ys);
  const RhsFunction frozen = [&p](double tt, std::span<const double> yy, std::span<double> dy) {
    p.rhs_frozen(tt, yy, dy);
    for (double v : dy) {
      if (!std::isfinite(v)) return 1;  // recoverable, as in rhs_callback
    }
    return 0;
  };
  int failure = 0;
  d->jacobian_rhs += difference_quotient_jacobian(
      frozen, t, ys, std::span<const double>(N_VGetArrayPointer(fy), n),
      std::span<const double>(N_VGetArrayPointer(ewt), n), h,
      std::span<double>(SUNDenseMatrix_Data(jac), n * n), &failure);
  return failure;
}

int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user) {
  const auto* d = static_cast<UserData*>(user);
  d->problem->events(t, std::span<const double>(N_VGetArrayPointer(y), d->problem->size),
                     std::span<double>(g, d->problem->event_count));
  for (std::size_t k = 0; k < d->problem->event_count; ++k) {
    if (t < d->hold_until[k]) g[k] = d->hold_sign[k];
  }
  return 0;
}

}  // namespace

std::size_t difference_quotient_jacobian(const RhsFunction& f, double t, std::span<const double> y,
                                         std::span<const double> fy, std::span<const double> ewt, double h,
                                         std::span<double> jacobian, int* failure) {
  const std::size_t n = y.size();
  constexpr double kUround = std::numeric_limits<double>::epsilon();
  constexpr double kMinIncMult = 1000.0;  // CVODE's MIN_INC_MULT
  const double srur = std::sqrt(kUround);
  double sum = 0.0;  // ||fy||_wrms, as N_VWrmsNorm
  for (std::size_t i = 0; i < n; ++i) sum += (fy[i] * ewt[i]) * (fy[i] * ewt[i]);
  const double fnorm = std::sqrt(sum / static_cast<double>(n));
  const double min_inc = fnorm != 0.0 ? kMinIncMult * std::abs(h) * kUround * static_cast<double>(n) * fnorm : 1.0;
  std::vector<double> yj(y.begin(), y.end()), ftemp(n);
  std::size_t calls = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const double inc = std::max(srur * std::abs(y[j]), min_inc / ewt[j]);
    yj[j] = y[j] + inc;
    const int r = f(t, yj, ftemp);
    ++calls;
    if (r != 0) {
      if (failure) *failure = r;
      return calls;
    }
    yj[j] = y[j];
    const double inc_inv = 1.0 / inc;
    // N_VLinearSum(inc_inv, ftemp, -inc_inv, fy, column j), which the
    // serial vector computes as inc_inv (ftemp - fy).
    for (std::size_t i = 0; i < n; ++i) jacobian[j * n + i] = inc_inv * (ftemp[i] - fy[i]);
  }
  if (failure) *failure = 0;
  return calls;
}

CvodeIntegrator::CvodeIntegrator(CvodeOptions o) : options_(o) {
  if (!(o.rtol > 0.0) || !std::isfinite(o.rtol)) bad_setting("rtol", "finite and > 0", o.rtol);
  if (!(o.atol > 0.0) || !std::isfinite(o.atol)) bad_setting("atol", "finite and > 0", o.atol);
  if (!(o.max_step > 0.0)) bad_setting("max_step", "> 0", o.max_step);
  if (o.max_steps <= 0) bad_setting("max_steps", "> 0", static_cast<double>(o.max_steps));
}

CvodeStats CvodeIntegrator::run(const CvodeProblem& p, std::vector<double>& x, double t0, double t_end,
                                std::span<const double> grid) const {
  if (x.size() != p.size) bad_setting("state size", "system.size() = " + std::to_string(p.size), x.size());
  if (!(t_end > t0)) bad_setting("t_end", "> t0 = " + number(t0), t_end);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid[i] < t0 || grid[i] > t_end || (i > 0 && !(grid[i] > grid[i - 1]))) {
      bad_setting("output time " + std::to_string(i), "increasing and in [t0, t_end]", grid[i]);
    }
  }
  const sunindextype n = static_cast<sunindextype>(p.size);
  double t = t0;
  UserData data{&p, {}, 0, std::vector<double>(p.event_count, -std::numeric_limits<double>::infinity()),
                std::vector<double>(p.event_count, 0.0)};
  auto check = [&](int flag, const char* call) {
    if (flag < 0) {
      // CVodeGetReturnFlagName returns a malloc'ed string the caller frees.
      char* raw_name = CVodeGetReturnFlagName(flag);
      const std::string name = raw_name ? raw_name : "unknown flag";
      std::free(raw_name);
      throw std::runtime_error(std::string("CVODE ") + call + " failed at t = " + number(t) + ": " + name +
                               (data.last_message.empty() ? "" : " (" + data.last_message + ")") +
                               "; last good state " + state_text(x));
    }
  };
  auto require = [&](const void* object, const char* call) {
    if (!object) throw std::runtime_error(std::string("CVODE ") + call + " failed to allocate");
  };

  SUNContext raw_context = nullptr;
  if (SUNContext_Create(nullptr, &raw_context) != 0) throw std::runtime_error("CVODE SUNContext_Create failed");
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> context(raw_context);
  std::unique_ptr<_generic_N_Vector, VectorDeleter> y(N_VNew_Serial(n, raw_context));
  require(y.get(), "N_VNew_Serial");
  std::unique_ptr<_generic_N_Vector, VectorDeleter> yk(N_VNew_Serial(n, raw_context));
  require(yk.get(), "N_VNew_Serial");
  std::copy(x.begin(), x.end(), N_VGetArrayPointer(y.get()));
  std::unique_ptr<void, MemoryDeleter> mem(
      CVodeCreate(options_.method == CvodeMethod::bdf ? CV_BDF : CV_ADAMS, raw_context));
  require(mem.get(), "CVodeCreate");
  check(CVodeSetErrHandlerFn(mem.get(), error_handler, &data), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem.get(), rhs_callback, t0, y.get()), "CVodeInit");
  check(CVodeSetUserData(mem.get(), &data), "CVodeSetUserData");
  check(CVodeSStolerances(mem.get(), options_.rtol, options_.atol), "CVodeSStolerances");
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> a(SUNDenseMatrix(n, n, raw_context));
  require(a.get(), "SUNDenseMatrix");
  std::unique_ptr<_generic_SUNLinearSolver, SolverDeleter> ls(SUNLinSol_Dense(y.get(), a.get(), raw_context));
  require(ls.get(), "SUNLinSol_Dense");
  check(CVodeSetLinearSolver(mem.get(), ls.get(), a.get()), "CVodeSetLinearSolver");
  data.cvode = mem.get();
  const bool frozen_jacobian = options_.frozen_mode_jacobian && p.freeze && p.rhs_frozen;
  if (frozen_jacobian) check(CVodeSetJacFn(mem.get(), jacobian_callback), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem.get(), options_.max_steps), "CVodeSetMaxNumSteps");
  if (std::isfinite(options_.max_step)) check(CVodeSetMaxStep(mem.get(), options_.max_step), "CVodeSetMaxStep");
  check(CVodeSetStopTime(mem.get(), t_end), "CVodeSetStopTime");
  if (p.event_count > 0) {
    check(CVodeRootInit(mem.get(), static_cast<int>(p.event_count), root_callback), "CVodeRootInit");
    check(CVodeSetNoInactiveRootWarn(mem.get()), "CVodeSetNoInactiveRootWarn");
  }

  CvodeStats stats;
  long total_steps = 0, total_rhs = 0, total_jac = 0, total_nli = 0, total_etf = 0, total_ls_rhs = 0;
  auto accumulate = [&] {
    long v = 0;
    check(CVodeGetNumSteps(mem.get(), &v), "CVodeGetNumSteps");
    total_steps += v;
    check(CVodeGetNumRhsEvals(mem.get(), &v), "CVodeGetNumRhsEvals");
    total_rhs += v;
    check(CVodeGetNumJacEvals(mem.get(), &v), "CVodeGetNumJacEvals");
    total_jac += v;
    check(CVodeGetNumLinRhsEvals(mem.get(), &v), "CVodeGetNumLinRhsEvals");
    total_ls_rhs += v;
    check(CVodeGetNumNonlinSolvIters(mem.get(), &v), "CVodeGetNumNonlinSolvIters");
    total_nli += v;
    check(CVodeGetNumErrTestFails(mem.get(), &v), "CVodeGetNumErrTestFails");
    total_etf += v;
  };

  std::size_t next = 0;  // next output time to report
  auto report_up_to = [&](double until) {
    while (next < grid.size() && grid[next] <= until) {
      if (grid[next] == t0 && t == t0) {
        p.observer(grid[next], std::span<const double>(x));
      } else {
        check(CVodeGetDky(mem.get(), grid[next], 0, yk.get()), "CVodeGetDky");
        p.observer(grid[next], std::span<const double>(N_VGetArrayPointer(yk.get()), p.size));
      }
      ++next;
    }
  };
  report_up_to(t0);
  std::vector<int> roots(p.event_count);
  while (t < t_end) {
    sunrealtype t_reached = t;
    const int flag = CVode(mem.get(), t_end, y.get(), &t_reached, CV_ONE_STEP);
    check(flag, "CVode");
    const double* yp = N_VGetArrayPointer(y.get());
    report_up_to(t_reached);
    t = t_reached;
    x.assign(yp, yp + p.size);
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(mem.get(), roots.data()), "CVodeGetRootInfo");
      bool stop = false;
      for (std::size_t k = 0; k < p.event_count; ++k) {
        if (roots[k] == 0) continue;
        ++stats.events_located;
        stop = p.on_event(t, std::span<double>(x), k, roots[k]) || stop;
        if (options_.event_rearm_delay_s > 0.0) {
          data.hold_until[k] = t + options_.event_rearm_delay_s;
          data.hold_sign[k] = roots[k];  // the sign g_k has just taken
        }
      }
      if (stop) {
        stats.stopped_by_event = true;
        break;
      }
      // Restart across the discontinuity the event marks (cvDisc_dns.c).
      accumulate();
      std::copy(x.begin(), x.end(), N_VGetArrayPointer(y.get()));
      check(CVodeReInit(mem.get(), t, y.get()), "CVodeReInit");
      ++stats.restarts;
    }
  }
  accumulate();
  stats.steps = static_cast<std::size_t>(total_steps);
  stats.rhs_evaluations = static_cast<std::size_t>(total_rhs + total_ls_rhs) + data.jacobian_rhs;
  stats.frozen_mode_jacobian = frozen_jacobian;
  stats.jacobian_evaluations = static_cast<std::size_t>(total_jac);
  stats.nonlinear_iterations = static_cast<std::size_t>(total_nli);
  stats.error_test_failures = static_cast<std::size_t>(total_etf);
  return stats;
}

}  // namespace coscad
