// SPDX-License-Identifier: MIT
#pragma once
// Dormand-Prince 8(5,3): the explicit Runge-Kutta pair of order 8 with the error estimate
// and the 7th-order continuous extension of Hairer's dop853 (Hairer, Norsett & Wanner,
// Solving ODEs I, section II.10; coefficients as in dop853.f and SciPy's DOP853).
//   stages:  k_s = f(t + c_s h, x + h sum_{j<s} a_sj k_j),  s = 0..11 (k_0 = f(t, x))
//   step:    x_new = x + h sum_j b_j k_j,  b_j = a_12,j;  k_12 = f(t + h, x_new) (FSAL)
//   error:   err5 = h sum_j E5_j k_j, err3 = h sum_j E3_j k_j, combined in the scaled norm as
//            |err| = |err5|^2 / sqrt(N (|err5|^2 + 0.01 |err3|^2))   (order 7 in h)
//   dense:   three more stages k_13..k_15, then x(t0 + theta h) = x0 + theta (F0 + (1 - theta)
//            (F1 + theta (F2 + (1 - theta) (F3 + theta (F4 + (1 - theta) (F5 + theta F6))))))
// Per accepted step 15 right-hand sides (11 stages, the FSAL end derivative and 3 for the
// dense output, which complete_dense() takes only for accepted steps). Fixed-size state: no
// heap allocation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "vibroimpact/integration/dormand_prince.hpp"

namespace vibroimpact {

namespace dop853_coefficients {
inline constexpr std::array<double, 16> kC = {0.0, 0.05260015195876773, 0.0789002279381516, 0.1183503419072274, 0.2816496580927726, 0.3333333333333333, 0.25, 0.3076923076923077, 0.6512820512820513, 0.6, 0.8571428571428571, 1.0, 1.0, 0.1, 0.2, 0.7777777777777778};
inline constexpr std::array<std::array<double, 16>, 16> kA = {{
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402, 0.008273789163814023, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671, 20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193, 15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927, -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188, 27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303, 0.6433927460157636, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034, 0.04471061572777259, 0.0, 0.0, 0.0, 0.0},
    {0.056167502283047954, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25350021021662483, -0.2462390374708025, -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699, -0.008298, 0.0, 0.0, 0.0},
    {0.03183464816350214, 0.0, 0.0, 0.0, 0.0, 0.028300909672366776, 0.053541988307438566, -0.05492374857139099, 0.0, 0.0, -0.00010834732869724932, 0.0003825710908356584, -0.00034046500868740456, 0.1413124436746325, 0.0, 0.0},
    {-0.42889630158379194, 0.0, 0.0, 0.0, 0.0, -4.697621415361164, 7.683421196062599, 4.06898981839711, 0.3567271874552811, 0.0, 0.0, 0.0, -0.0013990241651590145, 2.9475147891527724, -9.15095847217987, 0.0}}};
inline constexpr std::array<double, 13> kE3 = {-0.18980075407240762, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003, -5.801203960010585, -0.4226823213237919, -0.1521609496625161, 0.20136540080403034, 0.02265179219836082, 0.0};
inline constexpr std::array<double, 13> kE5 = {0.01312004499419488, 0.0, 0.0, 0.0, 0.0, -1.2251564463762044, -0.4957589496572502, 1.6643771824549864, -0.35032884874997366, 0.3341791187130175, 0.08192320648511571, -0.022355307863886294, 0.0};
inline constexpr std::array<std::array<double, 16>, 4> kD = {{
    {-8.428938276109013, 0.0, 0.0, 0.0, 0.0, 0.5667149535193777, -3.0689499459498917, 2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883, 0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356, -4.436036387594894},
    {10.427508642579134, 0.0, 0.0, 0.0, 0.0, 242.28349177525817, 165.20045171727028, -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398, -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448, 35.81684148639408},
    {19.985053242002433, 0.0, 0.0, 0.0, 0.0, -387.0373087493518, -189.17813819516758, 527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838, 0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716, 11.99229113618279},
    {-25.69393346270375, 0.0, 0.0, 0.0, 0.0, -154.18974869023643, -231.5293791760455, 357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605, -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564}}};
}  // namespace dop853_coefficients

/// Dense output over one accepted step [t0, t0 + h]: x(t0 + theta h), theta in [0, 1]; may
/// be cut at an event (t_end < t0 + h) keeping the full step's scale h.
template <std::size_t N>
struct DormandPrince853Dense {
  double t0 = 0.0, h = 0.0, t_end = 0.0;
  Vector<N> x0{};
  std::array<Vector<N>, 7> f{};  // F0..F6 of the continuous extension, state units

  double t1() const { return t_end; }
  void truncate(double t) { t_end = t; }
  void evaluate(double t, Vector<N>& x) const {
    const double theta = h != 0.0 ? (t - t0) / h : 0.0;
    const double theta1 = 1.0 - theta;
    for (std::size_t i = 0; i < N; ++i)
      x[i] = x0[i] + theta * (f[0][i] + theta1 * (f[1][i] + theta * (f[2][i] + theta1 * (f[3][i] +
             theta * (f[4][i] + theta1 * (f[5][i] + theta * f[6][i]))))));
  }
};

template <std::size_t N>
class DormandPrince853 {
 public:
  static constexpr int kOrder = 8;
  static constexpr int kErrorOrder = 7;
  static constexpr bool kAdaptive = true;
  /// Exponents of the PI step-size controller for an order-7 estimate: alpha = 1/8 - 0.75
  /// beta (beta = 0.04, as for dopri5) and 1/8 after a rejection.
  static constexpr double kStepErrorExponent = 0.125 - 0.75 * 0.04;
  static constexpr double kStepRejectionExponent = 0.125;
  using Dense = DormandPrince853Dense<N>;

  /// One step of size h from (t, x) with derivative dxdt: the 8th-order solution, its
  /// derivative (FSAL) and the 5th-order error estimate h sum E5_j k_j.
  template <class System>
  void step(const System& system, double t, const Vector<N>& x, const Vector<N>& dxdt, double h, Vector<N>& x_new,
            Vector<N>& dxdt_new, Vector<N>& error) {
    using namespace dop853_coefficients;
    k_[0] = dxdt;
    x_ = x;
    stages(system, t, h, std::make_index_sequence<11>{});
    combine<12>(x, h, x_new, std::make_index_sequence<12>{});
    system.derivative(t + h, x_new, dxdt_new);
    k_[12] = dxdt_new;
    for (std::size_t i = 0; i < N; ++i) {
      double e5 = 0.0, e3 = 0.0;
      for (std::size_t j = 0; j < 13; ++j) {
        e5 += kE5[j] * k_[j][i];
        e3 += kE3[j] * k_[j][i];
      }
      error[i] = h * e5;
      error3_[i] = h * e3;
    }
    last_t_ = t;
    last_h_ = h;
  }

  /// The scaled error norm of the last step (Hairer's combination of the 5th- and
  /// 3rd-order estimates), with the integrator's tolerances.
  double scaled_error_norm(const Vector<N>& error, const Vector<N>& x0, const Vector<N>& x1, double rtol,
                           const Vector<N>& atol) const {
    double sum5 = 0.0, sum3 = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double scale = atol[i] + rtol * std::max(std::abs(x0[i]), std::abs(x1[i]));
      const double r5 = error[i] / scale, r3 = error3_[i] / scale;
      sum5 += r5 * r5;
      sum3 += r3 * r3;
    }
    if (sum5 == 0.0 && sum3 == 0.0) return 0.0;
    return sum5 / std::sqrt(static_cast<double>(N) * (sum5 + 0.01 * sum3));
  }

  /// The three extra stages of the continuous extension, for an accepted step (call after
  /// step(), before dense()).
  template <class System>
  void complete_dense(const System& system) {
    extra_stage<13>(system, std::make_index_sequence<13>{});
    extra_stage<14>(system, std::make_index_sequence<14>{});
    extra_stage<15>(system, std::make_index_sequence<15>{});
  }

  /// Dense output of the last step (after complete_dense()).
  void dense(const Vector<N>& x, const Vector<N>& dxdt, const Vector<N>& x_new, const Vector<N>& dxdt_new,
             Dense& out) const {
    using namespace dop853_coefficients;
    const double h = last_h_;
    out.t0 = last_t_;
    out.h = h;
    out.t_end = last_t_ + h;
    out.x0 = x;
    for (std::size_t i = 0; i < N; ++i) {
      const double dy = x_new[i] - x[i];
      out.f[0][i] = dy;
      out.f[1][i] = h * dxdt[i] - dy;
      out.f[2][i] = 2.0 * dy - h * (dxdt_new[i] + dxdt[i]);
      for (std::size_t r = 0; r < 4; ++r) {
        double sum = 0.0;
        for (std::size_t j = 0; j < 16; ++j) sum += kD[r][j] * k_[j][i];
        out.f[3 + r][i] = h * sum;
      }
    }
  }

 private:
  /// out = x + h sum_{j < S} a_Sj k_j.
  template <std::size_t S, std::size_t... J>
  void combine(const Vector<N>& x, double h, Vector<N>& out, std::index_sequence<J...>) const {
    using namespace dop853_coefficients;
    for (std::size_t i = 0; i < N; ++i) out[i] = x[i] + h * ((kA[S][J] * k_[J][i]) + ...);
  }
  template <class System, std::size_t... S>
  void stages(const System& system, double t, double h, std::index_sequence<S...>) {
    (stage<S + 1>(system, t, h, std::make_index_sequence<S + 1>{}), ...);
  }
  template <std::size_t S, class System, std::size_t... J>
  void stage(const System& system, double t, double h, std::index_sequence<J...> js) {
    Vector<N> y;
    combine<S>(x_, h, y, js);
    system.derivative(t + dop853_coefficients::kC[S] * h, y, k_[S]);
  }
  template <std::size_t S, class System, std::size_t... J>
  void extra_stage(const System& system, std::index_sequence<J...> js) {
    stage<S>(system, last_t_, last_h_, js);
  }

  std::array<Vector<N>, 16> k_{};
  Vector<N> x_{}, error3_{};
  double last_t_ = 0.0, last_h_ = 0.0;
};

}  // namespace vibroimpact
