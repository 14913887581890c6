// Adaptive Dormand-Prince 8(5,3) ("DOP853") with its 7th-order dense output
// and event location.
//
// References: P. J. Prince, J. R. Dormand, "High order embedded Runge-Kutta
// formulae", J. Comp. Appl. Math. 7 (1981) 67-75; E. Hairer, S. P. Norsett,
// G. Wanner, "Solving Ordinary Differential Equations I", 2nd ed., Springer
// 1993: section II.5 (the method DOP853, its error estimator), II.6 (the
// dense output of order 7), II.4 (controller, starting step); Hairer's code
// DOP853 (version of 2004) for the controller defaults and CONTD8.
//
// The method: 12 stages k_0..k_11 give the 8th-order solution
//   x_new = x + h sum_{j<12} b_j k_j     (b = row 12 of a below),
// and k_12 = f(t + h, x_new) is the next step's k_0 (FSAL). The 5th-order
// solution is not propagated: it and a 3rd-order one only measure the
// error, with e5_i = h sum_j e5_j k_j,i and e3_i = h sum_j (b_j - bhh_j) k_j,i
// (bhh: the 3rd-order weights, on k_0, k_8 and k_11):
//   E5 = sum_i (e5_i / sk_i)^2,  E3 = sum_i (e3_i / sk_i)^2,
//   err = E5 / sqrt(n (E5 + 0.01 E3))    (err = 0 when E5 + 0.01 E3 = 0),
// sk_i = atol + rtol max(|x_i|, |x_new_i|); accepted when err <= 1. For small
// h, E5 ~ h^12 and E3 ~ h^8, so err ~ E5 / (0.1 sqrt(n E3)) ~ h^8: the
// controller exponent is 1/8 (DOP853's expo1 = 1/8 - 0.2 beta), with
// DOP853's defaults safety 0.9, min_factor 0.333, max_factor 6 and beta 0
// (an I controller).
// Stability function: a polynomial of degree 12 agreeing with exp(z) to z^8.
//
// Dense output (Hairer's CONTD8): three more stages k_13..k_15 (c = 0.1,
// 0.2, 7/9; rows 13..15 of a, which read k_12 = f(t_{n+1}, x_{n+1})), built
// only for a step where something reads the dense output (an output time,
// an event, on_step), and then
//   u(t_n + s h) = r0 + s (r1 + s1 (r2 + s (r3 + s1 (r4 + s (r5 + s1 (r6 + s r7)))))),
//   s1 = 1 - s, r0 = x_n, r1 = x_{n+1} - x_n, r2 = h k_0 - r1,
//   r3 = r1 - h k_12 - r2, r(4+m) = h sum_j d_mj k_j (m = 0..3),
// of order 7. It returns x_n and x_{n+1} bit for bit at the step ends.
//
// Everything else (options and their checks, fixed-step mode, the output
// grid, events and their location and firing, hard failures and their
// messages) is exactly as for RK45 (solvers/rk45_integrator.h's header
// comment; the code is solvers/explicit_rk_driver.h, shared), with "Dop853Integrator"
// in the messages. Differences from Hairer's code: f(t_{n+1}, x_{n+1}) is
// evaluated in every trial step (Hairer's only after acceptance: one rhs call
// more per rejected step, and the event functions come with it); a step
// whose last 30 % (kAlignFraction) holds an output time is shortened to end
// there, so that time reads the step's end state, of order 8, and needs no
// dense output (its 3 stages and 4 rows); and there is no stiffness
// detection (in Hairer's code it only stops a run it diagnoses as stiff; it
// saves no step).
//
// Statistics: ExplicitRkStats. Each step attempt costs exactly 12 rhs calls
// (stages 2..13, stage 1 is FSAL), each dense output built 3, so
//   rhs_evaluations = 12 (steps + rejected_steps) + dense_output_stages
//                     + initial_step_probes + restarts.
//
// The stage sums x + h sum_j a_ij k_j take, as RK45's, one rounding per
// term where the target has FMA (solvers/rk_stage_sums.h, RkStageSums).
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "solvers/explicit_rk_driver.h"

namespace coscad {

// The DOP853 coefficients: c, a (rows 1..11 the stages, 12 the weights b,
// 13..15 the dense-output stages), e5, the 3rd-order weights bhh, and d.
namespace dop853_detail {
using Row = std::array<double, 16>;
// A row of the tableau from its nonzero entries {j, a_j}.
constexpr Row row(std::initializer_list<std::pair<int, double>> entries) {
  Row r{};
  for (const auto& [j, v] : entries) r[static_cast<std::size_t>(j)] = v;
  return r;
}
}  // namespace dop853_detail

struct Dop853Tableau {
  static constexpr int kStages = 16;   // 12 stages, f at the new point, 3 for dense output
  static constexpr int kFsalStage = 12;
  using Row = dop853_detail::Row;
  static constexpr auto row = dop853_detail::row;
  static constexpr std::array<double, kStages> c = {
      0.0, 0.526001519587677318785587544488e-01, 0.789002279381515978178381316732e-01,
      0.118350341907227396726757197510, 0.281649658092772603273242802490, 0.333333333333333333333333333333,
      0.25, 0.307692307692307692307692307692, 0.651282051282051282051282051282,
      0.6, 0.857142857142857142857142857142, 1.0,
      1.0, 0.1, 0.2,
      0.777777777777777777777777777778};
  static constexpr std::array<std::array<double, kStages>, kStages> a = {
      row({}),
      // stage 1
      row({{0, 5.26001519587677318785587544488e-2}}),
      // stage 2
      row({{0, 1.97250569845378994544595329183e-2}, {1, 5.91751709536136983633785987549e-2}}),
      // stage 3
      row({{0, 2.95875854768068491816892993775e-2}, {2, 8.87627564304205475450678981324e-2}}),
      // stage 4
      row({{0, 2.41365134159266685502369798665e-1}, {2, -8.84549479328286085344864962717e-1},
           {3, 9.24834003261792003115737966543e-1}}),
      // stage 5
      row({{0, 3.7037037037037037037037037037e-2}, {3, 1.70828608729473871279604482173e-1},
           {4, 1.25467687566822425016691814123e-1}}),
      // stage 6
      row({{0, 3.7109375e-2}, {3, 1.70252211019544039314978060272e-1},
           {4, 6.02165389804559606850219397283e-2}, {5, -1.7578125e-2}}),
      // stage 7
      row({{0, 3.70920001185047927108779319836e-2}, {3, 1.70383925712239993810214054705e-1},
           {4, 1.07262030446373284651809199168e-1}, {5, -1.53194377486244017527936158236e-2},
           {6, 8.27378916381402288758473766002e-3}}),
      // stage 8
      row({{0, 6.24110958716075717114429577812e-1}, {3, -3.36089262944694129406857109825},
           {4, -8.68219346841726006818189891453e-1}, {5, 2.75920996994467083049415600797e1},
           {6, 2.01540675504778934086186788979e1}, {7, -4.34898841810699588477366255144e1}}),
      // stage 9
      row({{0, 4.77662536438264365890433908527e-1}, {3, -2.48811461997166764192642586468},
           {4, -5.90290826836842996371446475743e-1}, {5, 2.12300514481811942347288949897e1},
           {6, 1.52792336328824235832596922938e1}, {7, -3.32882109689848629194453265587e1},
           {8, -2.03312017085086261358222928593e-2}}),
      // stage 10
      row({{0, -9.3714243008598732571704021658e-1}, {3, 5.18637242884406370830023853209},
           {4, 1.09143734899672957818500254654}, {5, -8.14978701074692612513997267357},
           {6, -1.85200656599969598641566180701e1}, {7, 2.27394870993505042818970056734e1},
           {8, 2.49360555267965238987089396762}, {9, -3.0467644718982195003823669022}}),
      // stage 11
      row({{0, 2.27331014751653820792359768449}, {3, -1.05344954667372501984066689879e1},
           {4, -2.00087205822486249909675718444}, {5, -1.79589318631187989172765950534e1},
           {6, 2.79488845294199600508499808837e1}, {7, -2.85899827713502369474065508674},
           {8, -8.87285693353062954433549289258}, {9, 1.23605671757943030647266201528e1},
           {10, 6.43392746015763530355970484046e-1}}),
      // stage 12 (FSAL, f at the new point): b, the 8th-order weights
      row({{0, 5.42937341165687622380535766363e-2}, {5, 4.45031289275240888144113950566},
           {6, 1.89151789931450038304281599044}, {7, -5.8012039600105847814672114227},
           {8, 3.1116436695781989440891606237e-1}, {9, -1.52160949662516078556178806805e-1},
           {10, 2.01365400804030348374776537501e-1}, {11, 4.47106157277725905176885569043e-2}}),
      // stage 13 (dense output)
      row({{0, 5.61675022830479523392909219681e-2}, {6, 2.53500210216624811088794765333e-1},
           {7, -2.46239037470802489917441475441e-1}, {8, -1.24191423263816360469010140626e-1},
           {9, 1.5329179827876569731206322685e-1}, {10, 8.20105229563468988491666602057e-3},
           {11, 7.56789766054569976138603589584e-3}, {12, -8.298e-3}}),
      // stage 14 (dense output)
      row({{0, 3.18346481635021405060768473261e-2}, {5, 2.83009096723667755288322961402e-2},
           {6, 5.35419883074385676223797384372e-2}, {7, -5.49237485713909884646569340306e-2},
           {10, -1.08347328697249322858509316994e-4}, {11, 3.82571090835658412954920192323e-4},
           {12, -3.40465008687404560802977114492e-4}, {13, 1.41312443674632500278074618366e-1}}),
      // stage 15 (dense output)
      row({{0, -4.28896301583791923408573538692e-1}, {5, -4.69762141536116384314449447206},
           {6, 7.68342119606259904184240953878}, {7, 4.06898981839711007970213554331},
           {8, 3.56727187455281109270669543021e-1}, {12, -1.39902416515901462129418009734e-3},
           {13, 2.9475147891527723389556272149}, {14, -9.15095847217987001081870187138}}),
  };
  // The 5th-order error weights (ER in DOP853).
  static constexpr std::array<double, kStages> e5 =
      row({{0, 0.1312004499419488073250102996e-1}, {5, -0.1225156446376204440720569753e+1},
           {6, -0.4957589496572501915214079952}, {7, 0.1664377182454986536961530415e+1},
           {8, -0.3503288487499736816886487290}, {9, 0.3341791187130174790297318841},
           {10, 0.8192320648511571246570742613e-1}, {11, -0.2235530786388629525884427845e-1}});
  // Rows 4..7 of the dense output (D in CONTD8's preparation).
  static constexpr std::array<std::array<double, kStages>, 4> d = {
      row({{0, -0.84289382761090128651353491142e+1}, {5, 0.56671495351937776962531783590},
           {6, -0.30689499459498916912797304727e+1}, {7, 0.23846676565120698287728149680e+1},
           {8, 0.21170345824450282767155149946e+1}, {9, -0.87139158377797299206789907490},
           {10, 0.22404374302607882758541771650e+1}, {11, 0.63157877876946881815570249290},
           {12, -0.88990336451333310820698117400e-1}, {13, 0.18148505520854727256656404962e+2},
           {14, -0.91946323924783554000451984436e+1}, {15, -0.44360363875948939664310572000e+1}}),
      row({{0, 0.10427508642579134603413151009e+2}, {5, 0.24228349177525818288430175319e+3},
           {6, 0.16520045171727028198505394887e+3}, {7, -0.37454675472269020279518312152e+3},
           {8, -0.22113666853125306036270938578e+2}, {9, 0.77334326684722638389603898808e+1},
           {10, -0.30674084731089398182061213626e+2}, {11, -0.93321305264302278729567221706e+1},
           {12, 0.15697238121770843886131091075e+2}, {13, -0.31139403219565177677282850411e+2},
           {14, -0.93529243588444783865713862664e+1}, {15, 0.35816841486394083752465898540e+2}}),
      row({{0, 0.19985053242002433820987653617e+2}, {5, -0.38703730874935176555105901742e+3},
           {6, -0.18917813819516756882830838328e+3}, {7, 0.52780815920542364900561016686e+3},
           {8, -0.11573902539959630126141871134e+2}, {9, 0.68812326946963000169666922661e+1},
           {10, -0.10006050966910838403183860980e+1}, {11, 0.77771377980534432092869265740},
           {12, -0.27782057523535084065932004339e+1}, {13, -0.60196695231264120758267380846e+2},
           {14, 0.84320405506677161018159903784e+2}, {15, 0.11992291136182789328035130030e+2}}),
      row({{0, -0.25693933462703749003312586129e+2}, {5, -0.15418974869023643374053993627e+3},
           {6, -0.23152937917604549567536039109e+3}, {7, 0.35763911791061412378285349910e+3},
           {8, 0.93405324183624310003907691704e+2}, {9, -0.37458323136451633156875139351e+2},
           {10, 0.10409964950896230045147246184e+3}, {11, 0.29840293426660503123344363579e+2},
           {12, -0.43533456590011143754432175058e+2}, {13, 0.96324553959188282948394950600e+2},
           {14, -0.39177261675615439165231486172e+2}, {15, -0.14972683625798562581422125276e+3}}),
  };
  // The 3rd-order weights (BHH1..3 of DOP853), on k_0, k_8 and k_11.
  static constexpr Row bhh = row({{0, 0.244094488188976377952755905512},
                                  {8, 0.733846688281611857341361741547},
                                  {11, 0.220588235294117647058823529412e-1}});

  // The weight of k_j in a row: a[row] for row = 1..15; e5 and the dense
  // rows d[0..3] for the negative rows below.
  static constexpr int kE5Row = -1;
  static constexpr int kDenseRow0 = -3;  // d[m] is row kDenseRow0 - m
  static constexpr double coefficient(int row_index, std::size_t j) {
    if (row_index >= 0) return a[static_cast<std::size_t>(row_index)][j];
    if (row_index == kE5Row) return e5[j];
    return d[static_cast<std::size_t>(kDenseRow0 - row_index)][j];
  }
};

// The settings (solvers/rk_controller.h), with the controller defaults of
// Hairer's DOP853: safety 0.9, step ratio in [0.333, 6], beta 0 (I).
using Dop853Options = ExplicitRkOptions<ControllerDefaults{0.9, 0.333, 6.0, 0.0}>;
using Dop853Stats = ExplicitRkStats;

// The 7th-order continuous extension of one accepted step (see above).
class Dop853DenseOutput : public RkDenseOutput<Dop853DenseOutput, 8> {
 public:
  static constexpr const char* kName = "Dop853DenseOutput";
  explicit Dop853DenseOutput(std::size_t n) : RkDenseOutput(n) {}

  // Component i of u(t_0 + s h), s1 = 1 - s.
  double value(std::size_t i, double s, double s1) const {
    const auto& [r0, r1, r2, r3, r4, r5, r6, r7] = r_;
    return r0[i] + s * (r1[i] + s1 * (r2[i] + s * (r3[i] + s1 * (r4[i] + s * (r5[i] +
           s1 * (r6[i] + s * r7[i]))))));
  }

  // Set by the integrator after each accepted step (public for tests):
  // k[j] = stage derivative j, all 16 (k[12] = f(t1, x1)).
  void assign(double t0, double t1, std::span<const double> x0, std::span<const double> x1,
              const std::array<std::vector<double>, Dop853Tableau::kStages>& k) {
    const double* kp[Dop853Tableau::kStages];
    for (std::size_t j = 0; j < k.size(); ++j) kp[j] = k[j].data();
    assign(t0, t1, x0.data(), x1.data(), kp, x1_.size());
  }
  // The same from the stage pointers, n = the state size (std::size_t, or a
  // std::integral_constant when it is known at compile time): r0..r3 and the
  // four dense rows r4..r7 in one pass over the components, each k_j read
  // once (RkStageSums::combine_many, the bits of four combine() calls).
  template <class Count>
  void assign(double t0, double t1, const double* x0, const double* x1, const double* const* k,
              Count n) {
    using T = Dop853Tableau;
    using Sums = RkStageSums<T>;
    t0_ = t0;
    t1_ = t1;
    const double h = t1 - t0;
    const double* f0 = k[0];
    const double* f1 = k[T::kFsalStage];
    for (std::size_t i = 0; i < n; ++i) set_hermite(i, h, x0[i], x1[i], f0[i], f1[i]);
    double* const rows[4] = {r_[4].data(), r_[5].data(), r_[6].data(), r_[7].data()};
    Sums::combine_many(std::integer_sequence<int, T::kDenseRow0, T::kDenseRow0 - 1, T::kDenseRow0 - 2,
                                             T::kDenseRow0 - 3>{},
                       rows, h, n, k, std::make_index_sequence<T::kStages>{});
  }
};

class Dop853Integrator
    : public ExplicitRkDriver<Dop853Integrator, Dop853Options, Dop853Tableau::kStages> {
 public:
  static constexpr int order() { return 8; }
  static constexpr int dense_output_order() { return 7; }

  explicit Dop853Integrator(Dop853Options options = {}) : ExplicitRkDriver(options) {}

 private:
  friend class ExplicitRkDriver<Dop853Integrator, Dop853Options, Dop853Tableau::kStages>;
  friend class ExplicitRkStages<Dop853Integrator, Dop853Tableau::kStages>;
  using T = Dop853Tableau;
  using Tableau = Dop853Tableau;
  using Sums = RkStageSums<Dop853Tableau>;
  using Dense = Dop853DenseOutput;
  static constexpr const char* kName = "Dop853Integrator";
  static constexpr int kFsalStage = T::kFsalStage;
  static constexpr int kStagesPerStep = 12;  // stages 2..13 (stage 1 is FSAL)
  static constexpr int kDenseStages = 3;     // stages 14..16, for the dense output only
  static constexpr int kInitialStepOrder = 8;
  // A step whose last 30 % holds an output time ends there (ExplicitRkDriver:
  // the output is then the step's end state, without the 3 dense stages);
  // 0.3 measured best of 0, 0.1 .. 0.5 on the basic case (time at matched error).
  static constexpr double kAlignFraction = 0.3;
  static constexpr double kErr3Weight = 0.01;  // DOP853: err = E5 / sqrt(n (E5 + 0.01 E3))

  double controller_exponent() const { return 1.0 / 8.0 - 0.2 * options_.beta; }

  // One trial step: stages 2..13 into w.k[1..12], x_new; returns err^2. A
  // SecondOrderSplitSystem takes the stages in pairs (1, 2) .. (11, 12)
  // (ExplicitRkDriver::split_pair), with the same results.
  template <OdeSystem System>
  double attempt(const System& system, double t, double h, double t_next,
                 std::span<const double> x, Work& w, double* g) const {
    const std::array<double*, T::kStages> k = stage_pointers(w);
    if constexpr (SecondOrderSplitSystem<System>) {
      return with_half_size(system, x.size(), [&](auto n) {
        split_pairs<1>(system, t, h, t_next, x, w, k.data(), g, n);
        return error_square(t, h, t_next, x, w, k.data(), twice(n));
      });
    } else {
      stages<1, kFsalStage>(system, t, h, t_next, x, w, k.data(), g);
      return error_square(t, h, t_next, x, w, k.data(), x.size());
    }
  }

  // err^2 = E5^2 / (n (E5 + 0.01 E3)) (see the header comment), n = x.size()
  // (std::size_t or a std::integral_constant). e5 is its row of the tableau;
  // e3 = h sum_j (b_j - bhh_j) k_j is taken, as Hairer's code takes it, as
  // (x_new - x) - h (bhh_0 k_0 + bhh_8 k_8 + bhh_11 k_11): three terms
  // instead of eight (x_new - x = h sum_j b_j k_j up to a rounding of x,
  // far below the error it measures). k_12 (the next step's k_0), which
  // feeds no later state of this step, is checked in the same pass.
  template <class Count>
  double error_square(double t, double h, double t_next, std::span<const double> x, Work& w,
                      const double* const* k, Count n) const {
    constexpr auto weights = std::make_index_sequence<kFsalStage>{};
    Sums::combine<T::kE5Row, false>(w.xs.data(), nullptr, h, n, k, weights);
    if (n == 0) return 0.0;
    constexpr double bhh0 = T::bhh[0], bhh8 = T::bhh[8], bhh11 = T::bhh[11];
    const double* const k0 = k[0];
    const double* const k8 = k[8];
    const double* const k11 = k[11];
    const double* const e5 = w.xs.data();
    const double* const x_new = w.x_new.data();
    const double* const k12 = k[kFsalStage];
    double sum5[2] = {0.0, 0.0};
    double sum3[2] = {0.0, 0.0};
    double k12_zero = 0.0;  // k - k is 0 for a finite k, NaN otherwise
    for (std::size_t i = 0; i < n; ++i) {
      k12_zero += k12[i] - k12[i];
      const double sk = error_scale(x[i], x_new[i]);
      const double e3 = (x_new[i] - x[i]) - h * (bhh0 * k0[i] + bhh8 * k8[i] + bhh11 * k11[i]);
      double r5 = 0.0;
      double r3 = 0.0;
      if (sk > 0.0) {
        const double inverse = 1.0 / sk;
        r5 = e5[i] * inverse;
        r3 = e3 * inverse;
      } else {
        r5 = integrator_detail::scaled(e5[i], sk);
        r3 = integrator_detail::scaled(e3, sk);
      }
      sum5[i % 2] += r5 * r5;
      sum3[i % 2] += r3 * r3;
    }
    if (!(k12_zero == 0.0)) check_stage_derivative<kFsalStage>(k12, n, t, h, t_next, x);
    const double err5 = sum5[0] + sum5[1];
    const double err3 = sum3[0] + sum3[1];
    double deno = err5 + kErr3Weight * err3;
    if (!(deno > 0.0)) deno = 1.0;  // DOP853: both estimates zero
    return err5 * err5 / (static_cast<double>(n) * deno);
  }

  // The three dense-output stages and the continuous extension of the step.
  // A SecondOrderSplitSystem takes stages 13 and 14 as a pair and 15 alone
  // (ExplicitRkStages::split_pair, split_stage), with the same results.
  template <OdeSystem System>
  void build_dense(const System& system, Dense& dense, double t, double t_next,
                   std::span<const double> x, Work& w, Stats& stats) const {
    const double h = t_next - t;
    const std::array<double*, T::kStages> k = stage_pointers(w);
    auto finish = [&](auto size) {
      // k_15 feeds no later state (only the dense rows).
      check_stage_derivative<T::kStages - 1>(k[T::kStages - 1], x.size(), t, h, t_next, x);
      dense.assign(t, t_next, x.data(), w.x_new.data(), k.data(), size);
    };
    if constexpr (SecondOrderSplitSystem<System>) {
      with_half_size(system, x.size(), [&](auto n) {
        split_pair<kFsalStage + 1>(system, t, h, t_next, x, w, k.data(), nullptr, n);
        split_stage<kFsalStage + 3>(system, t, h, t_next, x, w, k.data(), n);
        finish(twice(n));
      });
    } else {
      stages<kFsalStage + 1, T::kStages - 1>(system, t, h, t_next, x, w, k.data(), nullptr);
      finish(x.size());
    }
    stats.rhs_evaluations += kDenseStages;
    stats.dense_output_stages += kDenseStages;
  }
};

}  // namespace coscad
