// Parity with the model authors' MATLAB code (BJCaasenbrood/soft-robot-model-MATLAB, src/Model.m at
// 5dfb831, MIT licence): M, C qd, G, K q, the creep terms and H at several states, and the static
// equilibria under constant pressures, against numbers that code computes under GNU Octave 7.3.
//
// How the numbers were produced (the script is not part of softik): Model.m's private methods
// made public in a scratch copy, then
//   mdl = Model(1, 'Tsim', 1, 'Creep', true);
//   mdl = mdl.setMass(0.017); mdl = mdl.setRadius(0.013); mdl = mdl.setDamping([0.01, 3.02e-7]);
//   mdl = mdl.set('ke', [223.4, 174.0, -45.55]); mdl = mdl.set('kb', [0.0131, 0.0123, -0.2129]);
// (the settings of examples/paper/val_1_link_openloop.m; l0 = 0.064 m, the class default), and
// for each state [M, C, K, ~, R, G, p, ~, ~, Vg, G1, G2, Klm] = mdl.computeLagrangian(q, qd) at
// Sstep = 200, 400 and 800 spatial steps (setElements), combined by two Richardson steps for
// the code's second-order (Ralston RK2) quadrature, f = (8 R(800) - R(400)) / 7 with
// R(S) = (4 f(S) - f(S/2)) / 3: the last step changed no entry by more than 6.5e-8 of itself,
// so the code's own discretisation error in these numbers is well below the 1e-6 checked here.
// Recorded: M's lower triangle, C*qd, G, K*q, the backbone's tip p (from the same integration),
// the gravity energy Vg, and Klm*lam and -G1*lam - G2*qd (the creep force and rate, flow()).
// H is the input map of val_1_link_openloop.m's Controller (r0 = 2.34e-7, r1 = 1.6e-8).
// softik evaluates the same quantities in the code's conventions (MassConvention::Code) with 8
// Gauss-Legendre points (the default 4 are checked against 8 separately).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/actuator.hpp"
#include "core/dynamics.hpp"
#include "core/simulation.hpp"

namespace softik::core {
namespace {

struct CodeCase {
  double q[3], qd[3], lam[3];
  double M[6];  // lower triangle: 00 10 20 11 21 22
  double Cqd[3], G[3], Kq[3], tip[3], Vg;
  double creep_force[3], creep_rate[3];
};

// clang-format off
const CodeCase kCases[] = {
  // state 1: q = [0, 0, 0], qd = [0.10000000000000001, 2, -3], lam = [0, 0, 0]
  {{0, 0, 0}, {0.10000000000000001, 2, -3}, {0, 0, 0},
   {2.3210666666665817e-05, 0, 0, 2.9583300266755015e-08, 0, 2.9583300266755015e-08},
   {-2.4718431573264147e-07, 5.7042534399945216e-09, -8.5563801599917977e-09}, {0.0053366399999999229, 0, 0}, {0, 0, 0},
   {0, 0, 0.063999999999998045}, 0.0053366399999999229,
   {0, 0, 0}, {-0.052200000000000003, -0.0036386000000000001, 0.0054578999999999999}},  // extrapolation change 1.62e-09
  // state 2: q = [0.02, 3, -5], qd = [0.29999999999999999, -20, 10], lam = [0.001, -0.002, 0.00050000000000000001]
  {{0.02, 3, -5}, {0.29999999999999999, -20, 10}, {0.001, -0.002, 0.00050000000000000001},
   {2.2597628451102495e-05, -1.4166336430307913e-08, 2.3610560717180015e-08, 2.9223747234307541e-08, 1.824013215332166e-11, 2.920429109334379e-08},
   {-9.10174784148655e-06, -1.7449774711189095e-07, 8.8188542693575475e-08}, {0.0051715620622991574, -1.0828344635378218e-05, 1.8047241058963635e-05}, {0.99980300283093426, 0.00019082831622235902, -0.00031804719370393165},
   {0.0061944875491172441, -0.01032414591519543, 0.063775323351005248}, 0.0052749933035451399,
   {0.00052300000000000003, -3.0599999999999998e-05, 7.6499999999999996e-06}, {-0.47760000000000002, 0.089098000000000011, -0.031371000000000003}},  // extrapolation change 6.45e-08
  // state 3: q = [-0.050000000000000003, 10, 4], qd = [-0.20000000000000001, 15, 30], lam = [-0.0040000000000000001, 0.01, 0]
  {{-0.050000000000000003, 10, 4}, {-0.20000000000000001, 15, 30}, {-0.0040000000000000001, 0.01, 0},
   {2.3858371048567869e-05, -4.6470516060904777e-08, -1.8588206424361809e-08, 3.0307337612645609e-08, -8.6998755291420805e-11, 3.04900349987575e-08},
   {-2.0053271120705363e-05, -1.0676972592478066e-07, -1.766049519241087e-07}, {0.0053985851091327306, -3.529205290296471e-05, -1.4116821161185859e-05}, {-2.652253108749155, 0.0010142933951681104, 0.00040571735806724414},
   {0.018697743952959232, 0.0074790975811836807, 0.056098385195143471}, 0.0051286558536759869,
   {-0.0020920000000000001, 0.00015300000000000001, 0}, {1.3884000000000001, -0.29084950000000004, -0.054579000000000003}},  // extrapolation change 2.80e-08
  // state 4: q = [0.080000000000000002, -25, 15], qd = [0.29999999999999999, -20, 10], lam = [0.002, 0.0030000000000000001, -0.01]
  {{0.080000000000000002, -25, 15}, {0.29999999999999999, -20, 10}, {0.002, 0.0030000000000000001, -0.01},
   {1.8045739151526174e-05, 1.0050671809640541e-07, -6.0304030857843548e-08, 2.6329208194679502e-08, -3.658150667628494e-10, 2.5939005456799157e-08},
   {-8.9855615847478848e-06, -1.1590166731234864e-07, 6.9039535580881506e-08}, {0.0036641129194244838, 7.1811736144117744e-05, -4.3087041686470454e-05}, {4.6824749568204416, -0.0098002485913802201, 0.0058801491548281315},
   {-0.041003262545802346, 0.024601957527481289, 0.035442319765435472}, 0.0039572419529881079,
   {0.0010460000000000001, 4.5899999999999998e-05, -0.00015300000000000001}, {-0.79859999999999998, -0.042682000000000012, 0.245367}},  // extrapolation change 2.03e-08
  // state 5: q = [0.01, 0, 40], qd = [0.050000000000000003, 40, -5], lam = [0, 0, 0.0001]
  {{0.01, 0, 40}, {0.050000000000000003, 40, -5}, {0, 0, 0.0001},
   {1.6524673953571166e-05, 0, -1.382937570956373e-07, 2.4127949642026698e-08, 0, 2.6120805228114476e-08},
   {-1.6193137185461181e-05, 9.8742250264736262e-08, 3.6313130534319013e-07}, {0.002959865605112758, 0, -9.2213209229097758e-05}, {0.49547788266148685, 0, 0.0098189826870645463},
   {0, 0.046348616620816956, 0.013871224770443858}, 0.0029894642612367265,
   {0, 0, 1.53e-06}, {-0.026100000000000002, -0.072772000000000003, 0.0064609000000000003}},  // extrapolation change 5.45e-08
  // state 6: q = [0.029999999999999999, 0, -30], qd = [-0.40000000000000002, -10, 25], lam = [0.00050000000000000001, -0.00050000000000000001, 0.002]
  {{0.029999999999999999, 0, -30}, {-0.40000000000000002, -10, 25}, {0.00050000000000000001, -0.00050000000000000001, 0.002},
   {1.8727556350201913e-05, 0, 1.1941196428843313e-07, 2.6602170486708295e-08, 0, 2.7130395725142979e-08},
   {-1.2928070269912372e-05, 1.4649669555252064e-08, -2.211305210186449e-07}, {0.0037727598658148093, 0, 8.4946537847994816e-05}, {1.5217227387538887, 0, -0.012396999798958292},
   {0, -0.046080471355626269, 0.032261161263114485}, 0.0038859426618010561,
   {0.00026150000000000001, -7.6499999999999996e-06, 3.0599999999999998e-05}, {0.04830000000000001, 0.031371000000000003, -0.098194500000000004}},  // extrapolation change 4.34e-08
  // state 7: q = [-0.02, 17.320508075688775, 10], qd = [0.25, 30, -30], lam = [0.001, 0.001, 0.001]
  {{-0.02, 17.320508075688775, 10}, {0.25, 30, -30}, {0.001, 0.001, 0.001},
   {2.1818121711842536e-05, -7.6125162648901889e-08, -4.3950883147447379e-08, 2.9141589501906274e-08, -1.5922722994412591e-10, 2.9325449270047359e-08},
   {-2.9630270881926667e-05, 1.959011813361243e-07, -1.195335071925461e-07}, {0.0047414901343033897, -5.6504061826335263e-05, -3.262263530574192e-05}, {-0.99980300283093426, 0.0036284737394709768, 0.002094900290231056},
   {0.030268414680928269, 0.017475477363977129, 0.046942777154113345}, 0.0046466603316174587,
   {0.00052300000000000003, 1.5299999999999999e-05, 1.5299999999999999e-05}, {-0.45150000000000001, -0.080935000000000007, 0.028223000000000002}},  // extrapolation change 1.75e-08
  // state 8: q = [0.001, 0.0001, -0.00020000000000000001], qd = [0.01, 0.5, 0.20000000000000001], lam = [0, 0, 0]
  {{0.001, 0.0001, -0.00020000000000000001}, {0.01, 0.5, 0.20000000000000001}, {0, 0, 0},
   {2.3187479187241895e-05, -4.7535445333223362e-13, 9.5070890666446663e-13, 2.9566961473759619e-08, 3.2463143745345775e-20, 2.9566961473710984e-08},
   {-5.5141126082973157e-09, 1.4260630216945248e-10, 5.7042585322559232e-11}, {0.005331308691217721, -3.643146239950261e-10, 7.286292479900522e-10}, {0.049401478711662339, 5.120032392734149e-09, -1.0240064785468298e-08},
   {2.0500479999650071e-07, -4.1000959999300142e-07, 0.064063999997813342}, 0.0053366399999089306,
   {0, 0, 0}, {-0.0052200000000000007, -0.00090965000000000002, -0.00036386000000000003}},  // extrapolation change 5.16e-08
  // state 9: q = [-0.10000000000000001, -8, -12], qd = [0.5, -25, 5], lam = [-0.002, 0.0040000000000000001, -0.0060000000000000001]
  {{-0.10000000000000001, -8, -12}, {0.5, -25, 5}, {-0.002, 0.0040000000000000001, -0.0060000000000000001},
   {2.4713055993260049e-05, 3.6512652399095639e-08, 5.4768978598644624e-08, 3.1727702823356261e-08, -2.6870495044726063e-10, 3.1503782031316905e-08},
   {-1.2101142857681876e-05, -3.1304293500217614e-07, 7.8585836610900716e-08}, {0.0055203895820524441, 2.7527090257803268e-05, 4.1290635386704811e-05}, {-6.3388049092333683, -0.00082751955857969593, -0.0012412793378695441},
   {-0.013727984454450403, -0.020591976681675606, 0.04976253049645158}, 0.0049683506238469635,
   {-0.0010460000000000001, 6.1199999999999997e-05, -9.1799999999999995e-05}, {0.38100000000000001, -0.059941500000000002, 0.14903950000000002}},  // extrapolation change 1.31e-08

};
// clang-format on

RobotModel authors_robot() {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  m.segments[0].length_mm = 64.0;
  return m;
}

DynamicsConfig authors_params(int quadrature = 8) {
  DynamicsConfig p;  // the defaults are the code's values; spelled out here for the record
  p.line_density_kg_per_m = 0.017 / 0.064;
  p.radius_m = 0.013;
  p.mass_convention = MassConvention::Code;
  p.creep = true;
  p.quadrature_points = quadrature;
  return p;
}

// |a_i - b_i| <= rel |b_i| + floor for every entry; returns the largest |a_i - b_i| / |b_i| over
// the entries that are not exact zeros of the code.
double worst_relative(const double* a, const double* b, int n, double floor_abs, double rel,
                      const std::string& what) {
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(std::abs(a[i] - b[i]), rel * std::abs(b[i]) + floor_abs)
        << what << " entry " << i << ": ours " << a[i] << " code " << b[i];
    if (b[i] != 0.0) worst = std::max(worst, std::abs(a[i] - b[i]) / std::abs(b[i]));
  }
  return worst;
}

TEST(AuthorsParity, LagrangianTermsCreepAndInputMapMatchTheCode) {
  const RobotModel robot = authors_robot();
  PccDynamics dyn(robot, authors_params());
  DynamicsData d(dyn);
  double worst[8] = {};  // M, C qd, G, K q, creep force, creep rate, tip, V_g
  int index = 0;
  for (const CodeCase& c : kCases) {
    ++index;
    const Eigen::Vector3d q(c.q[0], c.q[1], c.q[2]), qd(c.qd[0], c.qd[1], c.qd[2]);
    const Eigen::Vector3d lam(c.lam[0], c.lam[1], c.lam[2]);
    dyn.evaluate(q, qd, PccDynamics::kMass | PccDynamics::kCoriolis, d);
    const std::string at = "state " + std::to_string(index);
    // M entries relative to their own size; the floor sqrt(M_ii M_jj) 1e-12 for exact zeros.
    const int lower[6][2] = {{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}, {2, 2}};
    const double diag[3] = {c.M[0], c.M[3], c.M[5]};
    for (int i = 0; i < 6; ++i) {
      const double ours = d.M(lower[i][0], lower[i][1]);
      const double scale = std::sqrt(diag[lower[i][0]] * diag[lower[i][1]]);
      worst[0] =
          std::max(worst[0], worst_relative(&ours, &c.M[i], 1, 1e-12 * scale, 1e-6, at + " M"));
      EXPECT_EQ(d.M(lower[i][0], lower[i][1]), d.M(lower[i][1], lower[i][0]));
    }
    auto floor_of = [](const double* v) {
      return 1e-12 * std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 1e-300;
    };
    worst[1] = std::max(
        worst[1], worst_relative(d.Cqd.data(), c.Cqd, 3, floor_of(c.Cqd), 1e-6, at + " C qd"));
    worst[2] =
        std::max(worst[2], worst_relative(d.G.data(), c.G, 3, floor_of(c.G), 1e-6, at + " G"));
    worst[3] =
        std::max(worst[3], worst_relative(d.Kq.data(), c.Kq, 3, floor_of(c.Kq), 1e-6, at + " K q"));
    Eigen::Vector3d force, rate;
    for (int j = 0; j < 3; ++j) {
      force[j] = dyn.creep_gain()[j] * lam[j];
      rate[j] = -dyn.creep_decay()[j] * lam[j] - dyn.creep_coupling()[j] * qd[j];
    }
    worst[4] = std::max(worst[4], worst_relative(force.data(), c.creep_force, 3, 1e-300, 1e-12,
                                                 at + " creep force"));
    worst[5] = std::max(
        worst[5], worst_relative(rate.data(), c.creep_rate, 3, 1e-300, 1e-12, at + " creep rate"));
    const Eigen::Vector3d tip = dyn.tip_position_m(q);
    worst[6] = std::max(worst[6],
                        worst_relative(tip.data(), c.tip, 3, floor_of(c.tip), 1e-6, at + " tip"));
    worst[7] =
        std::max(worst[7], worst_relative(&d.gravity_energy, &c.Vg, 1, 1e-300, 1e-6, at + " V_g"));
  }
  const char* names[8] = {"M", "C qd", "G", "K q", "creep force", "creep rate", "tip", "V_g"};
  for (int i = 0; i < 8; ++i) {
    std::printf("max relative difference to the code, %-11s: %.2e\n", names[i], worst[i]);
    RecordProperty(std::string("max_rel_diff_") + names[i], std::to_string(worst[i]));
  }
  // The input map: val_1_link_openloop.m's H, row by row.
  const double code_H[9] = {2.34e-07,
                            2.34e-07,
                            2.34e-07,
                            0,
                            1.3856406460551019e-08,
                            -1.3856406460551014e-08,
                            -1.6000000000000001e-08,
                            7.9999999999999972e-09,
                            8.0000000000000071e-09};
  const Eigen::MatrixXd H = input_map(ActuatorConfig{}, 1, false);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(H(r, c), code_H[3 * r + c], 1e-12 * 2.34e-7) << r << ", " << c;
}

TEST(AuthorsParity, DefaultQuadratureIsCloseToTheExactIntegrals) {
  // The default 4 Gauss-Legendre points (one four-lane chunk of the one-segment kernel) against
  // the code's (extrapolated) integrals: what the simulation's speed costs in accuracy over the
  // same states, measured 5.4e-5 (M), 1.3e-6 (G), 6.2e-5 (C qd) relative; the code's own
  // quadrature at the validation scripts' Sstep = 15 is off by ~4e-3.
  PccDynamics dyn(authors_robot(), authors_params(4));
  DynamicsData d(dyn);
  double worst_m = 0.0, worst_g = 0.0, worst_c = 0.0;
  for (const CodeCase& c : kCases) {
    dyn.evaluate(Eigen::Vector3d(c.q[0], c.q[1], c.q[2]),
                 Eigen::Vector3d(c.qd[0], c.qd[1], c.qd[2]),
                 PccDynamics::kMass | PccDynamics::kCoriolis, d);
    const double m_diag[3] = {d.M(0, 0), d.M(1, 1), d.M(2, 2)};
    const double code_diag[3] = {c.M[0], c.M[3], c.M[5]};
    for (int i = 0; i < 3; ++i)
      worst_m = std::max(worst_m, std::abs(m_diag[i] / code_diag[i] - 1.0));
    const double gn = std::hypot(c.G[0], std::hypot(c.G[1], c.G[2]));
    const double cn = std::hypot(c.Cqd[0], std::hypot(c.Cqd[1], c.Cqd[2]));
    for (int i = 0; i < 3; ++i) {
      worst_g = std::max(worst_g, std::abs(d.G[i] - c.G[i]) / gn);
      worst_c = std::max(worst_c, std::abs(d.Cqd[i] - c.Cqd[i]) / cn);
    }
  }
  std::printf("4 points: M diagonal %.1e, G %.1e, C qd %.1e (relative)\n", worst_m, worst_g,
              worst_c);
  EXPECT_LT(worst_m, 1e-4);
  EXPECT_LT(worst_g, 1e-5);
  EXPECT_LT(worst_c, 1e-4);
}

// Static equilibria of the code under constant pressures: K(q) q + G(q) = H u solved with the
// code's computeLagrangian (Newton, finite-difference Jacobian, to |r| < 1e-18) at Sstep = 100,
// 200, 400, the tip p from the same integration, Richardson-extrapolated from 200 and 400 (the 200
// -> 400 change is 1.5e-5 mm). The code's equilibrium for [20, 0, 0] kPa bends l0 |kappa| = 18.25
// deg toward phi = -90 deg; [10, 10, 10] stays straight (eps = 3.41e-5); [30, 10, 20] bends 17.73
// deg toward -120 deg.
struct CodeEquilibrium {
  double u_kpa[3];
  double tip_mm[3];
};
const CodeEquilibrium kEquilibria[] = {
    {{20, 0, 0}, {0.0, -10.1082074424, 62.9221707498}},
    {{10, 10, 10}, {0.0, 0.0, 64.0021811068}},
    {{30, 10, 20}, {-4.91210711239, -8.50801909089, 62.9948407225}},
};

TEST(AuthorsParity, StaticEquilibriaUnderConstantPressuresAreTheCodes) {
  // Ours two ways: the static balance K(q) q + G(q) = H u solved by Newton on our terms, and the
  // end state of a 4 s simulation from rest under the held pressures (creep on; it vanishes at
  // rest). Both within 0.01 mm of the code's tip.
  const RobotModel robot = authors_robot();
  SimulationConfig cfg;
  cfg.dynamics = authors_params(4);
  cfg.controller.mode = ControllerMode::Pressures;
  cfg.rate_hz = 1000.0;
  PccDynamics dyn(robot, authors_params());
  DynamicsData d(dyn);
  const Eigen::MatrixXd H = input_map(cfg.actuator, 1, false);
  for (const CodeEquilibrium& e : kEquilibria) {
    const Eigen::Vector3d u = 1e3 * Eigen::Vector3d(e.u_kpa[0], e.u_kpa[1], e.u_kpa[2]);
    const Eigen::VectorXd tau = H * u;
    auto residual = [&](const Eigen::VectorXd& q) {
      dyn.evaluate(q, Eigen::VectorXd::Zero(3), PccDynamics::kForcesOnly, d);
      return Eigen::VectorXd(d.Kq + d.G - tau);
    };
    Eigen::VectorXd q = Eigen::Vector3d(0.0, 0.1, -0.1);
    for (int it = 0; it < 40; ++it) {
      const Eigen::VectorXd r = residual(q);
      Eigen::Matrix3d J;
      for (int j = 0; j < 3; ++j) {
        Eigen::VectorXd dq = Eigen::VectorXd::Zero(3);
        dq[j] = 1e-7 * (1 + std::abs(q[j]));
        J.col(j) = (residual(q + dq) - r) / dq[j];
      }
      q -= J.lu().solve(r);
    }
    ASSERT_LT(residual(q).norm(), 1e-15);
    const Eigen::Vector3d code(e.tip_mm[0], e.tip_mm[1], e.tip_mm[2]);
    const Eigen::Vector3d ours = 1e3 * dyn.tip_position_m(q);
    EXPECT_LT((ours - code).norm(), 0.01)
        << "u = " << u.transpose() << " ours " << ours.transpose();
    // The simulated rest state.
    cfg.pressures.t_s = {0.0, 4.0};
    cfg.pressures.u_pa = StateRows{u, u};
    Result<SimLog> r = simulate(robot, cfg, IkTrack{});
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_FALSE(r.value().failed) << r.value().failure;
    const Eigen::Vector3d sim = r.value().tip_mm.back();
    EXPECT_LT((sim - code).norm(), 0.01) << "simulated " << sim.transpose();
    std::printf(
        "u = [%g, %g, %g] kPa: |ours - code| = %.2e mm (static), %.2e mm (simulated, 4 s)\n",
        e.u_kpa[0], e.u_kpa[1], e.u_kpa[2], (ours - code).norm(), (sim - code).norm());
  }
}

}  // namespace
}  // namespace softik::core
