// Explicit Euler, symplectic Euler and RK4 against closed forms: the lecture's two-mass exercise,
// measured convergence orders, energy behaviour, single spring-mass stability limits, pins and
// momentum conservation.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "cloth/explicit_integrators.h"
#include "cloth/simulator.h"
#include "cloth_test_scenes.h"
#include "hand_grid.h"
#include "two_mass.h"

namespace animkit::cloth {
namespace {

using test::TwoMass;
using test::TwoMassSolution;
using test::initial_state;
using test::loglog_slope;
using test::mechanical_energy;

constexpr IntegratorType kExplicit[] = {IntegratorType::ExplicitEuler,
                                        IntegratorType::SymplecticEuler, IntegratorType::RK4};

// Largest position error of the two masses at time T after n steps of `type`.
double two_mass_error(const TwoMass& p, IntegratorType type, double T, int n) {
  const Model model = test::two_mass_model(p);
  const System system(model, ForceField{p.gravity});
  auto integrator = make_integrator(type);
  State s = initial_state(model);
  const double h = T / n;
  for (int k = 0; k < n; ++k) integrator->step(system, s, h);
  const test::TwoMassState ref = TwoMassSolution(p).at(T);
  return std::max((s.x.row(0).transpose() - ref.p1).norm(), (s.x.row(1).transpose() - ref.p2).norm());
}

TEST(ClothExplicit, TwoMassMatchesClosedFormAtSmallSteps) {
  // Under-damped, with centre-of-mass motion and gravity; plus the critical and over-damped
  // regimes for RK4.
  TwoMass p;
  p.v1 = Vec3(0.4, 0.0, 0.0);
  p.v2 = Vec3(-0.1, 0.0, 0.0);
  p.gravity = Vec3(0.0, 0.0, -9.81);
  const double T = 1.0;
  // First order: the free fall alone leaves g h T / 2 = 2.5e-4 m at h = 5e-5 s.
  EXPECT_LT(two_mass_error(p, IntegratorType::ExplicitEuler, T, 20000), 5e-4);
  EXPECT_LT(two_mass_error(p, IntegratorType::SymplecticEuler, T, 20000), 5e-4);
  EXPECT_LT(two_mass_error(p, IntegratorType::RK4, T, 1000), 1e-9);

  TwoMass critical = p;
  critical.kd = 2.0 * std::sqrt(p.ks * p.m1 * p.m2 / (p.m1 + p.m2));
  ASSERT_EQ(TwoMassSolution(critical).regime(), test::Damping::Critical);
  EXPECT_LT(two_mass_error(critical, IntegratorType::RK4, T, 1000), 1e-9);
  TwoMass over = p;
  over.kd = 30.0;
  ASSERT_EQ(TwoMassSolution(over).regime(), test::Damping::Over);
  EXPECT_LT(two_mass_error(over, IntegratorType::RK4, T, 1000), 1e-8);
}

TEST(ClothExplicit, TwoMassConvergenceOrders) {
  TwoMass p;
  p.v1 = Vec3(0.4, 0.0, 0.0);
  const double T = 1.0;
  struct Case {
    IntegratorType type;
    std::vector<int> steps;
    double lo, hi;
  };
  const Case cases[] = {{IntegratorType::ExplicitEuler, {1000, 2000, 4000, 8000}, 0.9, 1.1},
                        {IntegratorType::SymplecticEuler, {1000, 2000, 4000, 8000}, 0.9, 1.1},
                        {IntegratorType::RK4, {50, 100, 200, 400}, 3.8, 4.2}};
  for (const Case& c : cases) {
    std::vector<double> h, err;
    for (int n : c.steps) {
      h.push_back(T / n);
      err.push_back(two_mass_error(p, c.type, T, n));
    }
    const double order = loglog_slope(h, err);
    EXPECT_GE(order, c.lo) << to_string(c.type);
    EXPECT_LE(order, c.hi) << to_string(c.type);
  }
}

TEST(ClothExplicit, UndampedEnergyGrowthFactorsAreExact) {
  // For the undamped linear oscillator (collinear two-mass motion, centre of mass at rest) a
  // one-step method with amplification polynomial R multiplies the energy by |R(i omega h)|^2
  // each step: explicit Euler 1 + y^2, RK4 1 - y^6/72 + y^8/576 (y = omega h).
  TwoMass p;
  p.kd = 0.0;
  const Model model = test::two_mass_model(p);
  const System system(model, ForceField{Vec3::Zero()});
  const double omega = TwoMassSolution(p).omega0();
  const double e0 = TwoMassSolution(p).relative_energy(0.0);
  const int n = 5000;
  {
    const double y = 0.01, h = y / omega;
    ExplicitEuler euler;
    State s = initial_state(model);
    for (int k = 0; k < n; ++k) euler.step(system, s, h);
    const double expected = std::pow(1.0 + y * y, n);
    EXPECT_GT(expected, 1.6);
    EXPECT_NEAR(mechanical_energy(system, s) / e0, expected, 1e-9 * expected);
  }
  {
    const double y = 0.5, h = y / omega;
    RK4 rk4;
    State s = initial_state(model);
    for (int k = 0; k < n; ++k) rk4.step(system, s, h);
    const double expected = std::pow(1.0 - std::pow(y, 6) / 72.0 + std::pow(y, 8) / 576.0, n);
    EXPECT_LT(expected, 0.9);
    EXPECT_NEAR(mechanical_energy(system, s) / e0, expected, 1e-9);
  }
}

TEST(ClothExplicit, SymplecticEulerEnergyBoundedAndOscillating) {
  TwoMass p;
  p.kd = 0.0;
  const Model model = test::two_mass_model(p);
  const System system(model, ForceField{Vec3::Zero()});
  const double omega = TwoMassSolution(p).omega0();
  const double y = 0.05, h = y / omega;
  const double period = 2.0 * M_PI / omega;
  const int per_period = static_cast<int>(std::ceil(period / h));
  const int periods = 200;
  SymplecticEuler integrator;
  State s = initial_state(model);
  const double e0 = mechanical_energy(system, s);
  double first = 0.0, last = 0.0;
  int sign_changes = 0;
  double previous = 0.0;
  for (int k = 1; k <= periods * per_period; ++k) {
    integrator.step(system, s, h);
    const double err = (mechanical_energy(system, s) - e0) / e0;
    if (k <= 10 * per_period) first = std::max(first, std::abs(err));
    if (k > (periods - 10) * per_period) {
      last = std::max(last, std::abs(err));
      if (err * previous < 0.0) ++sign_changes;
    }
    previous = err;
  }
  EXPECT_LT(first, y);             // O(omega h) and bounded...
  EXPECT_LE(last, 1.05 * first);   // ...without secular growth over 200 periods
  EXPECT_GT(last, 0.5 * first);
  EXPECT_GE(sign_changes, 3 * 10);  // oscillates about E0 (four sign changes a period)

  // Explicit Euler at the same step: grows.
  ExplicitEuler euler;
  State e = initial_state(model);
  for (int k = 0; k < 10 * per_period; ++k) euler.step(system, e, h);
  EXPECT_GT(mechanical_energy(system, e) / e0, 1.5);
}

TEST(ClothExplicit, RK4EnergyDriftFallsAsHToTheFourth) {
  // Nonlinear motion: the two masses rotate about their centre of mass while the spring stretches
  // (tangential initial velocity). Without damping the energy is conserved exactly. RK4's energy
  // error at a fixed time T is O(h^4) (its global order); it consists of a bounded, oscillating
  // h^4 part and a secular h^5 T part (the one-step energy error of RK4 on oscillations is
  // O(h^6), see UndampedEnergyGrowthFactorsAreExact), so the measured slope lies between 4 and 5
  // and tends to 4 as h falls. At T = 1 s and these steps the h^4 part dominates.
  Model model = test::two_mass_model(TwoMass{});
  model.springs.kd[0] = 0.0;
  model.v0.row(0) << 0.0, 2.0, 0.0;
  model.v0.row(1) << 0.0, -1.0, 0.0;
  const System system(model, ForceField{Vec3::Zero()});
  const double T = 1.0;
  std::vector<double> h, drift;
  for (int n : {200, 400, 800, 1600}) {
    RK4 rk4;
    State s = initial_state(model);
    const double e0 = mechanical_energy(system, s);
    for (int k = 0; k < n; ++k) rk4.step(system, s, T / n);
    h.push_back(T / n);
    drift.push_back(std::abs(mechanical_energy(system, s) - e0) / e0);
  }
  const double order = loglog_slope(h, drift);
  EXPECT_GE(order, 3.8);
  EXPECT_LE(order, 4.4);
  EXPECT_GT(drift[2] / drift[3], 14.5);  // halving h: 2^4 = 16
  EXPECT_LT(drift[2] / drift[3], 19.0);
  EXPECT_LT(drift[3], 1e-10);
}

// Single spring-mass: vertex 0 pinned at the origin, vertex 1 (mass m) at (A, 0, 0), one spring
// of rest length 0 and stiffness k: f = -k x exactly (linear in 3-D), omega = sqrt(k/m).
Model spring_mass(double k, double m, double amplitude) {
  Model model;
  model.x0 = Points::Zero(2, 3);
  model.x0(1, 0) = amplitude;
  model.v0 = Points::Zero(2, 3);
  model.mass = Eigen::Vector2d(1.0, m);
  model.springs.add(0, 1, 0.0, k, 0.0, SpringType::Structural);
  model.pinned = {0};
  return model;
}

// Largest |x| of the free vertex over n steps (h = y / omega).
double spring_mass_peak(IntegratorType type, double y, int n) {
  const double k = 100.0, m = 1.0, omega = std::sqrt(k / m);
  const Model model = spring_mass(k, m, 1.0);
  const System system(model, ForceField{Vec3::Zero()});
  auto integrator = make_integrator(type);
  State s = initial_state(model);
  double peak = 0.0;
  for (int i = 0; i < n && peak < 1e30; ++i) {
    integrator->step(system, s, y / omega);
    peak = std::max(peak, s.x.row(1).norm());
  }
  return peak;
}

// Runs the single spring-mass in the Simulator for n steps; returns its status.
RunStatus spring_mass_run(IntegratorType type, double y, long n) {
  const double k = 100.0, m = 1.0, omega = std::sqrt(k / m);
  Simulator sim(spring_mass(k, m, 1.0), ForceField{Vec3::Zero()}, type, y / omega);
  sim.run(n);
  return sim.status();
}

TEST(ClothExplicit, SymplecticEulerStabilityLimitIsTwo) {
  EXPECT_LT(spring_mass_peak(IntegratorType::SymplecticEuler, 1.98, 20000), 10.0);
  EXPECT_GT(spring_mass_peak(IntegratorType::SymplecticEuler, 2.02, 200), 1e6);
  EXPECT_FALSE(spring_mass_run(IntegratorType::SymplecticEuler, 1.98, 20000).diverged);
  const RunStatus bad = spring_mass_run(IntegratorType::SymplecticEuler, 2.02, 20000);
  EXPECT_TRUE(bad.diverged);
  EXPECT_NE(bad.cause.find("energy growth"), std::string::npos) << bad.message();
}

TEST(ClothExplicit, RK4StabilityLimits) {
  // Undamped oscillator (imaginary axis): |R(iy)| <= 1 iff y <= 2 sqrt(2) ~ 2.83.
  EXPECT_LE(spring_mass_peak(IntegratorType::RK4, 2.7, 2000), 1.0);
  EXPECT_LE(spring_mass_peak(IntegratorType::RK4, 2.8, 2000), 1.0);
  EXPECT_GT(spring_mass_peak(IntegratorType::RK4, 2.86, 2000), 1e6);
  EXPECT_GT(spring_mass_peak(IntegratorType::RK4, 2.9, 2000), 1e6);
  EXPECT_FALSE(spring_mass_run(IntegratorType::RK4, 2.7, 5000).diverged);
  EXPECT_TRUE(spring_mass_run(IntegratorType::RK4, 2.9, 5000).diverged);

  // Pure damping (real axis), a free vertex with air damping c: v_{n+1} = R(-c h) v_n, stable
  // iff c h <= 2.785.
  for (const double ch : {2.7, 2.9}) {
    Model model;
    model.x0 = Points::Zero(1, 3);
    model.v0 = Points::Zero(1, 3);
    model.v0(0, 0) = 1.0;
    model.mass = Eigen::VectorXd::Constant(1, 2.0);
    ForceField field{Vec3::Zero()};
    field.air_damping = 5.0;
    const System system(model, field);
    RK4 rk4;
    State s = initial_state(model);
    const int n = 200;
    for (int i = 0; i < n; ++i) rk4.step(system, s, ch / field.air_damping);
    const double z = -ch;
    const double r = 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
    EXPECT_NEAR(s.v(0, 0), std::pow(r, n), 1e-12 * std::max(1.0, std::pow(std::abs(r), n)));
    if (ch < 2.785) {
      EXPECT_LT(std::abs(s.v(0, 0)), 1e-6);
    } else {
      EXPECT_GT(std::abs(s.v(0, 0)), 1e6);
    }
  }
}

TEST(ClothExplicit, UndampedExplicitEulerGrowsForEveryStep) {
  // Energy grows by exactly (1 + y^2) per step, even at small y; the Simulator flags it at the
  // first step whose drift exceeds energy_growth times the initial energy:
  // k = ceil(ln(1 + growth) / ln(1 + y^2)).
  for (const double y : {0.05, 0.2, 1.0}) {
    const double growth = 1e3;
    const long expected = static_cast<long>(std::ceil(std::log1p(growth) / std::log1p(y * y)));
    const RunStatus st = spring_mass_run(IntegratorType::ExplicitEuler, y, 100000);
    ASSERT_TRUE(st.diverged) << "y = " << y;
    EXPECT_EQ(st.step, expected) << "y = " << y;
    EXPECT_NEAR(st.time, expected * y / 10.0, 1e-9 * expected);
    // ...and the amplitude does grow: within one more period |x| exceeds sqrt(1 + growth) A.
    const int period = static_cast<int>(std::ceil(2.0 * M_PI / y));
    EXPECT_GT(spring_mass_peak(IntegratorType::ExplicitEuler, y, static_cast<int>(expected) + period),
              std::sqrt(1.0 + growth));
  }
}

TEST(ClothExplicit, PinnedVerticesStayExactlyFixed) {
  test::HandGrid g;
  g.kd = 0.5;
  const Model model = test::hand_grid(g);
  ForceField field;
  field.wind = Vec3(1.0, 0.0, 2.0);
  field.drag_coefficient = 1.0;
  field.lift_coefficient = 0.5;
  const System system(model, field);
  for (IntegratorType type : kExplicit) {
    auto integrator = make_integrator(type);
    State s = initial_state(model);
    for (int k = 0; k < 300; ++k) integrator->step(system, s, 1e-3);
    for (int p : model.pinned) {
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(s.x(p, d), model.x0(p, d)) << to_string(type);
        EXPECT_EQ(s.v(p, d), 0.0) << to_string(type);
      }
    }
    EXPECT_GT((s.x - model.x0).norm(), 1e-3) << to_string(type);  // the rest moved
  }
}

TEST(ClothExplicit, DrivenPinsFollowTheirPath) {
  test::HandGrid g;
  Model model = test::hand_grid(g);
  const Vec3 start = model.x0.row(model.pinned[0]).transpose();
  const double amp = 0.05, freq = 2.0;
  model.pin_paths = {[=](double t) {
                       return Vec3(start + Vec3(amp * std::sin(2.0 * M_PI * freq * t), 0.0, 0.0));
                     },
                     PinPath()};
  const System system(model, ForceField{});
  for (IntegratorType type : kExplicit) {
    auto integrator = make_integrator(type);
    State s = initial_state(model);
    for (int k = 0; k < 100; ++k) {
      integrator->step(system, s, 1e-3);
      const Vec3 expected = model.pin_position(0, s.t);
      for (int d = 0; d < 3; ++d) EXPECT_EQ(s.x(model.pinned[0], d), expected[d]);
      const double speed = amp * 2.0 * M_PI * freq * std::cos(2.0 * M_PI * freq * s.t);
      EXPECT_NEAR(s.v(model.pinned[0], 0), speed, 1e-8);
      EXPECT_EQ(s.v(model.pinned[0], 1), 0.0);
      for (int d = 0; d < 3; ++d) EXPECT_EQ(s.x(model.pinned[1], d), model.x0(model.pinned[1], d));
    }
  }
}

TEST(ClothExplicit, LinearMomentumConservedWithoutExternalForces) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::HandGrid g;
  g.pin_top_corners = false;
  g.kd = 2.0;
  Model model = test::hand_grid(g);
  for (Eigen::Index i = 0; i < model.x0.rows(); ++i) {
    model.x0.row(i) += 0.02 * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    model.v0.row(i) << u(rng), u(rng), u(rng);
    model.mass[i] *= 1.0 + 0.5 * u(rng);
  }
  const System system(model, ForceField{Vec3::Zero()});
  const Vec3 p0 = (model.v0.array().colwise() * model.mass.array()).colwise().sum().transpose();
  const double scale = (model.v0.rowwise().norm().array() * model.mass.array()).sum();
  for (IntegratorType type : kExplicit) {
    auto integrator = make_integrator(type);
    State s = initial_state(model);
    for (int k = 0; k < 200; ++k) integrator->step(system, s, 1e-3);
    const Vec3 p = (s.v.array().colwise() * model.mass.array()).colwise().sum().transpose();
    EXPECT_LT((p - p0).norm(), 1e-13 * scale) << to_string(type);
    EXPECT_GT((s.v - model.v0).norm(), 0.1) << to_string(type);  // the springs did act
  }
}

TEST(ClothExplicit, ZeroLengthSpringsGiveNoNaN) {
  // Vertices 0 and 1 coincide (spring of rest length 0.5 and one of rest length 0); vertex 2 is
  // joined to them by zero-rest-length springs and passes through them.
  Model model;
  model.x0 = Points::Zero(3, 3);
  model.x0(2, 0) = 0.3;
  model.v0 = Points::Zero(3, 3);
  model.v0(2, 0) = -1.0;
  model.mass = Eigen::Vector3d(1.0, 1.0, 1.0);
  model.springs.add(0, 1, 0.5, 100.0, 1.0, SpringType::Structural);
  model.springs.add(0, 1, 0.0, 100.0, 1.0, SpringType::Shear);
  model.springs.add(1, 2, 0.0, 100.0, 1.0, SpringType::Bend);
  model.springs.add(0, 2, 0.0, 100.0, 1.0, SpringType::Bend);
  const System system(model, ForceField{Vec3::Zero()});
  Points f(3, 3);
  system.forces(0.0, model.x0, model.v0, f);
  ASSERT_TRUE(f.allFinite());
  for (IntegratorType type : kExplicit) {
    auto integrator = make_integrator(type);
    State s = initial_state(model);
    for (int k = 0; k < 500; ++k) integrator->step(system, s, 1e-3);
    EXPECT_TRUE(s.x.allFinite() && s.v.allFinite()) << to_string(type);
  }
}

// The explicit methods written the plain way: one System::forces call per stage into a #V by 3
// array, then separate element-wise updates (the lecture's formulas, as in the integrators'
// header). The integrators (and any fused or reordered kernel that replaces their loops) must
// reproduce them bit for bit.
void reference_step(IntegratorType type, const System& system, State& s, double h) {
  const Eigen::Index nv = s.x.rows();
  const Eigen::VectorXd& im = system.inverse_mass();
  Points f(nv, 3);
  auto accel = [&](double t, const Points& x, const Points& v) {
    system.forces(t, x, v, f);
    Points a(nv, 3);
    for (Eigen::Index i = 0; i < nv; ++i) {
      for (int d = 0; d < 3; ++d) a(i, d) = f(i, d) * im[i];
    }
    return a;
  };
  const double t = s.t;
  if (type == IntegratorType::ExplicitEuler || type == IntegratorType::SymplecticEuler) {
    const Points a = accel(t, s.x, s.v);
    for (Eigen::Index i = 0; i < nv; ++i) {
      for (int d = 0; d < 3; ++d) {
        if (type == IntegratorType::ExplicitEuler) {
          s.x(i, d) += s.v(i, d) * h;
          s.v(i, d) += a(i, d) * h;
        } else {
          s.v(i, d) += a(i, d) * h;
          s.x(i, d) += s.v(i, d) * h;
        }
      }
    }
  } else {
    State k2, k3, k4;
    const Points a1 = accel(t, s.x, s.v);
    k2.x = s.x + (0.5 * h) * s.v;
    k2.v = s.v + (0.5 * h) * a1;
    k2.t = t + 0.5 * h;
    apply_pins(system, k2.t, k2);
    const Points a2 = accel(k2.t, k2.x, k2.v);
    k3.x = s.x + (0.5 * h) * k2.v;
    k3.v = s.v + (0.5 * h) * a2;
    k3.t = t + 0.5 * h;
    apply_pins(system, k3.t, k3);
    const Points a3 = accel(k3.t, k3.x, k3.v);
    k4.x = s.x + h * k3.v;
    k4.v = s.v + h * a3;
    k4.t = t + h;
    apply_pins(system, k4.t, k4);
    const Points a4 = accel(k4.t, k4.x, k4.v);
    const double w = h / 6.0;
    for (Eigen::Index i = 0; i < nv; ++i) {
      for (int d = 0; d < 3; ++d) {
        const double dx = ((s.v(i, d) + 2.0 * k2.v(i, d)) + 2.0 * k3.v(i, d)) + k4.v(i, d);
        const double dv = ((a1(i, d) + 2.0 * a2(i, d)) + 2.0 * a3(i, d)) + a4(i, d);
        s.x(i, d) += w * dx;
        s.v(i, d) += w * dv;
      }
    }
  }
  s.t = t + h;
  apply_pins(system, s.t, s);
}

TEST(ClothExplicit, StepsEqualThePlainFormulasBitwise) {
  // A damped 64 x 40 grid (two vertex parts: tiles fused with the update, crossing springs) with
  // wind, air damping, one driven and one fixed pin, perturbed positions and random velocities;
  // 1 and 2 threads.
  test::HandGrid g;
  g.nx = 64;
  g.ny = 40;
  g.spacing = 0.025;
  g.kd = 0.01;
  Model model = test::jittered_grid(g, 3, 0.003);
  const Vec3 start = model.x0.row(model.pinned[0]).transpose();
  model.pin_paths = {[=](double t) { return Vec3(start + Vec3(0.0, 0.0, 0.1 * std::sin(7.0 * t))); },
                     PinPath()};
  ForceField field;
  field.wind = Vec3(1.0, 0.5, 2.0);
  field.drag_coefficient = 1.0;
  field.lift_coefficient = 0.4;
  field.gust_amplitude = 0.3;
  field.gust_frequency = 2.0;
  field.air_damping = 0.2;
  const System system(model, field);
  const int saved = omp_get_max_threads();
  for (IntegratorType type : kExplicit) {
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      auto integrator = make_integrator(type);
      State fused = initial_state(model), plain = initial_state(model);  // integrator, reference
      for (int k = 0; k < 20; ++k) {
        integrator->step(system, fused, 2e-4);
        reference_step(type, system, plain, 2e-4);
      }
      EXPECT_TRUE((fused.x.array() == plain.x.array()).all()) << to_string(type) << ", " << threads;
      EXPECT_TRUE((fused.v.array() == plain.v.array()).all()) << to_string(type) << ", " << threads;
      EXPECT_EQ(fused.t, plain.t);
      EXPECT_GT((fused.x - model.x0).norm(), 1e-4) << to_string(type);  // it did move
    }
  }
  omp_set_num_threads(saved);
}

TEST(ClothExplicit, FactoryNamesAndBadStep) {
  for (IntegratorType type : kExplicit) {
    EXPECT_EQ(make_integrator(type)->type(), type);
    EXPECT_EQ(integrator_from_string(to_string(type)), type);
  }
  EXPECT_EQ(integrator_from_string("rk4"), IntegratorType::RK4);
  EXPECT_EQ(integrator_from_string("SYMPLECTICEULER"), IntegratorType::SymplecticEuler);
  EXPECT_EQ(integrator_from_string("localglobal"), IntegratorType::LocalGlobal);
  try {
    integrator_from_string("Verlet");
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("Verlet"), std::string::npos);
  }
  const Model model = test::two_mass_model(TwoMass{});
  const System system(model, ForceField{});
  for (IntegratorType type : kExplicit) {
    auto integrator = make_integrator(type);
    State s = initial_state(model);
    EXPECT_THROW(integrator->step(system, s, 0.0), Error);
    EXPECT_THROW(integrator->step(system, s, -1e-3), Error);
    EXPECT_THROW(integrator->step(system, s, std::nan("")), Error);
    State wrong;
    wrong.x = Points::Zero(3, 3);
    wrong.v = Points::Zero(3, 3);
    EXPECT_THROW(integrator->step(system, wrong, 1e-3), Error);
  }
}

}  // namespace
}  // namespace animkit::cloth
