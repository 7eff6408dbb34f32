// Implicit Euler (Baraff-Witkin CG and direct, Newton) against the closed-form two-mass exercise,
// the exact energy decay of backward Euler on a harmonic oscillator, and each other.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cloth/implicit_euler.h"
#include "cloth/integrator.h"
#include "common/error.h"
#include "cloth_test_scenes.h"
#include "hand_grid.h"
#include "two_mass.h"

namespace animkit::cloth {
namespace {

using test::initial_state;
using test::loglog_slope;
using test::mechanical_energy;

constexpr double kPi = 3.14159265358979323846;

IntegratorOptions options_for(ImplicitSolve solve) {
  IntegratorOptions o;
  o.implicit_solve = solve;
  o.tolerance = 1e-11;
  o.max_iterations = 50;
  o.cg_max_iterations = 5000;
  return o;
}

const char* name(ImplicitSolve s) {
  switch (s) {
    case ImplicitSolve::BaraffWitkinCG: return "BaraffWitkinCG";
    case ImplicitSolve::BaraffWitkinDirect: return "BaraffWitkinDirect";
    case ImplicitSolve::Newton: return "Newton";
  }
  return "?";
}

const ImplicitSolve kAllSolves[] = {ImplicitSolve::BaraffWitkinCG, ImplicitSolve::BaraffWitkinDirect,
                                    ImplicitSolve::Newton};

TEST(ClothImplicitEuler, FirstOrderOnTheTwoMassExercise) {
  test::TwoMass p;  // m1 = 1, m2 = 2, ks = 50, kd = 0.5, l0 = 1, stretched to 1.3
  p.v1 = Vec3(0.4, 0.0, 0.0);
  const test::TwoMassSolution exact(p);
  const Model m = test::two_mass_model(p);
  const System sys(m, ForceField{Vec3::Zero()});
  const double T = 1.0;
  const test::TwoMassState ref = exact.at(T);
  for (ImplicitSolve solve : kAllSolves) {
    std::vector<double> hs, errors;
    for (int n : {100, 200, 400, 800, 1600}) {
      auto integrator = make_implicit_euler(options_for(solve));
      State s = initial_state(m);
      const double h = T / n;
      for (int k = 0; k < n; ++k) {
        const StepReport r = integrator->step(sys, s, h);
        ASSERT_TRUE(r.converged) << name(solve) << " " << r.stop_reason;
      }
      EXPECT_NEAR(s.t, T, 1e-12);
      hs.push_back(h);
      errors.push_back(std::max((s.x.row(0).transpose() - ref.p1).norm(),
                                (s.x.row(1).transpose() - ref.p2).norm()));
    }
    const double order = loglog_slope(hs, errors);
    EXPECT_GT(order, 0.9) << name(solve);
    EXPECT_LT(order, 1.1) << name(solve);
    EXPECT_LT(errors.back(), 5e-3) << name(solve);
  }
}

// One spring along x, vertex 0 pinned at the origin, vertex 1 (mass m) free: a linear oscillator
// with omega = sqrt(ks/m). Backward Euler maps (omega u, v) by a scaled rotation, so the energy
// 1/2 m v^2 + 1/2 ks u^2 falls by exactly 1 / (1 + (omega h)^2) per step.
TEST(ClothImplicitEuler, StableAndExactlyDissipativeFarBeyondTheExplicitBound) {
  const Model m = test::pinned_spring_oscillator();
  const System sys(m, ForceField{Vec3::Zero()});
  const double omega = 10.0, h = 1.0;  // omega h = 10
  const auto energy = test::pinned_spring_energy;
  for (ImplicitSolve solve : kAllSolves) {
    auto integrator = make_implicit_euler(options_for(solve));
    State s = initial_state(m);
    for (int k = 0; k < 4; ++k) {
      const double before = energy(s);
      integrator->step(sys, s, h);
      EXPECT_NEAR(energy(s) / before, 1.0 / (1.0 + omega * omega * h * h), 1e-9) << name(solve);
      EXPECT_EQ(s.x(0, 0), 0.0);
      EXPECT_EQ(s.x(0, 1), 0.0);
      EXPECT_EQ(s.x(0, 2), 0.0);
      EXPECT_EQ(s.v.row(0).norm(), 0.0);
      EXPECT_EQ(s.x(1, 1), 0.0);
    }
  }
}

TEST(ClothImplicitEuler, StiffGridStaysBoundedAndLosesEnergyAtLargeSteps) {
  Model m = test::perturbed_grid_5x5(0.0, 11, 0.2);
  // 25 vertices of 1/25 kg, ks = 500: omega = sqrt(ks/m) ~ 112 rad/s; h = 0.09 gives omega h ~ 10.
  const double h = 0.09;
  const System sys(m, ForceField{});
  for (ImplicitSolve solve : kAllSolves) {
    auto integrator = make_implicit_euler(options_for(solve));
    State s = initial_state(m);
    const double e0 = mechanical_energy(sys, s);
    for (int k = 0; k < 40; ++k) {
      integrator->step(sys, s, h);
      ASSERT_TRUE(s.x.allFinite() && s.v.allFinite()) << name(solve) << " step " << k;
      for (std::size_t q = 0; q < m.pinned.size(); ++q) {
        EXPECT_EQ(s.x.row(m.pinned[q]), m.x0.row(m.pinned[q])) << name(solve);
      }
    }
    EXPECT_LT(mechanical_energy(sys, s), e0) << name(solve);
    EXPECT_LT(sys.max_strain(s.x), 1.0) << name(solve);
  }
}

TEST(ClothImplicitEuler, DrivenPinsFollowTheirPathExactly) {
  Model m = test::perturbed_grid_5x5(0.5, 3, 0.05);
  const Vec3 start = m.x0.row(m.pinned[0]).transpose();
  m.pin_paths.resize(m.pinned.size());
  m.pin_paths[0] = [start](double t) {
    return Vec3(start + Vec3(0.1 * std::sin(2 * kPi * t), 0.0, 0.05 * t));
  };
  const System sys(m, ForceField{});
  for (ImplicitSolve solve : kAllSolves) {
    auto integrator = make_implicit_euler(options_for(solve));
    State s = initial_state(m);
    for (int k = 0; k < 10; ++k) {
      integrator->step(sys, s, 0.02);
      EXPECT_EQ(s.x.row(m.pinned[0]), m.pin_position(0, s.t).transpose()) << name(solve);
      EXPECT_EQ(s.x.row(m.pinned[1]), m.x0.row(m.pinned[1])) << name(solve);
    }
  }
}

// Baraff-Witkin's single linearization differs from the converged backward Euler step by
// O(h^3) in v and O(h^4) in x (undamped springs: the linearization error of f is O(h^2)). The
// grid is pre-tensioned (rest lengths 0.9 of the initial lengths) so that no spring is compressed
// and the definiteness fix of the linearized system is inactive.
TEST(ClothImplicitEuler, LinearizedStepApproachesNewtonAsHShrinks) {
  Model m = test::perturbed_grid_5x5(0.0, 7, 0.02);
  for (double& r : m.springs.rest_length) r *= 0.9;
  const System sys(m, ForceField{});
  std::vector<double> hs, dx, dvs;
  // omega h from 0.22 down to 0.014 (omega ~ 112 rad/s): the asymptotic range.
  for (double h : {2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4}) {
    auto bw = make_implicit_euler(options_for(ImplicitSolve::BaraffWitkinDirect));
    auto newton = make_implicit_euler(options_for(ImplicitSolve::Newton));
    State a = initial_state(m), b = initial_state(m);
    bw->step(sys, a, h);
    const StepReport r = newton->step(sys, b, h);
    ASSERT_TRUE(r.converged) << r.stop_reason;
    hs.push_back(h);
    dx.push_back((a.x - b.x).norm());
    dvs.push_back((a.v - b.v).norm());
  }
  EXPECT_NEAR(loglog_slope(hs, dvs), 3.0, 0.3);
  EXPECT_NEAR(loglog_slope(hs, dx), 4.0, 0.3);
}

TEST(ClothImplicitEuler, ConjugateGradientsMatchTheDirectSolve) {
  const Model m = test::perturbed_grid_5x5(0.3, 5, 0.1);
  ForceField field;
  field.air_damping = 0.2;
  field.wind = Vec3(2.0, 0.0, 1.0);
  field.drag_coefficient = 1.0;
  field.lift_coefficient = 0.5;
  const System sys(m, field);
  auto cg = make_implicit_euler(options_for(ImplicitSolve::BaraffWitkinCG));
  auto direct = make_implicit_euler(options_for(ImplicitSolve::BaraffWitkinDirect));
  State a = initial_state(m), b = initial_state(m);
  for (int k = 0; k < 3; ++k) {
    const StepReport rc = cg->step(sys, a, 1.0 / 30);
    const StepReport rd = direct->step(sys, b, 1.0 / 30);
    EXPECT_TRUE(rc.converged);
    EXPECT_EQ(rc.stop_reason, "tolerance");
    EXPECT_GT(rc.iterations, 1);
    EXPECT_LE(rc.residual, 1e-11);
    EXPECT_EQ(rd.stop_reason, "direct");
    EXPECT_LT(rd.residual, 1e-12);
  }
  EXPECT_LT((a.x - b.x).norm(), 1e-9 * b.x.norm());
  EXPECT_LT((a.v - b.v).norm(), 1e-8 * b.v.norm());
}

// Newton converges quadratically to the backward Euler equations, damping and wind included:
// x1 = x0 + h v1, M (v1 - v0) = h f(x1, v1, t + h), checked with System::forces.
TEST(ClothImplicitEuler, NewtonSolvesTheBackwardEulerEquations) {
  const Model m = test::perturbed_grid_5x5(0.8, 9, 0.2);
  ForceField field;
  field.air_damping = 0.3;
  field.wind = Vec3(1.0, 2.0, 3.0);
  field.drag_coefficient = 1.2;
  field.lift_coefficient = 0.4;
  const System sys(m, field);
  IntegratorOptions o = options_for(ImplicitSolve::Newton);
  o.tolerance = 1e-12;
  auto newton = make_implicit_euler(o);
  State s = initial_state(m);
  const double h = 0.05;
  const StepReport r = newton->step(sys, s, h);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.stop_reason, "tolerance");
  EXPECT_LE(r.residual, 1e-12);
  EXPECT_LE(r.iterations, 20);
  Points f(m.x0.rows(), 3);
  sys.forces(h, s.x, s.v, f);
  const auto mask = m.pinned_mask();
  double res = 0.0, scale = 0.0;
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
    if (mask[static_cast<std::size_t>(i)]) continue;
    res += (m.mass[i] * (s.v.row(i) - m.v0.row(i)) - h * f.row(i)).squaredNorm();
    scale += (m.mass[i] * (s.v.row(i) - m.v0.row(i))).squaredNorm();
    EXPECT_LT((s.x.row(i) - m.x0.row(i) - h * s.v.row(i)).norm(), 1e-14);
  }
  EXPECT_LT(std::sqrt(res / scale), 1e-10);

  o.max_iterations = 1;
  auto one = make_implicit_euler(o);
  State s1 = initial_state(m);
  const StepReport r1 = one->step(sys, s1, h);
  EXPECT_FALSE(r1.converged);
  EXPECT_EQ(r1.stop_reason, "max iterations");
  EXPECT_EQ(r1.iterations, 1);
}

TEST(ClothImplicitEuler, EveryVertexPinned) {
  Model m = test::perturbed_grid_5x5(0.0, 3, 0.1);
  m.pinned.clear();
  for (int i = 0; i < m.num_vertices(); ++i) m.pinned.push_back(i);
  const System sys(m, ForceField{});
  for (ImplicitSolve solve : kAllSolves) {
    auto integrator = make_implicit_euler(options_for(solve));
    State s = initial_state(m);
    const StepReport r = integrator->step(sys, s, 0.01);
    EXPECT_TRUE(r.converged) << name(solve) << " " << r.stop_reason;
    EXPECT_EQ(s.x, m.x0) << name(solve);
    EXPECT_EQ(s.v.norm(), 0.0) << name(solve);
  }
}

TEST(ClothImplicitEuler, RejectsBadInput) {
  const Model m = test::perturbed_grid_5x5(0.0, 1, 0.0);
  const System sys(m, ForceField{});
  auto integrator = make_implicit_euler(options_for(ImplicitSolve::Newton));
  State s = initial_state(m);
  EXPECT_THROW(integrator->step(sys, s, 0.0), Error);
  EXPECT_THROW(integrator->step(sys, s, -1.0), Error);
  EXPECT_THROW(integrator->step(sys, s, std::nan("")), Error);
  State wrong;
  wrong.x = Points::Zero(3, 3);
  wrong.v = Points::Zero(3, 3);
  EXPECT_THROW(integrator->step(sys, wrong, 0.01), Error);
  IntegratorOptions bad;
  bad.max_iterations = 0;
  EXPECT_THROW(make_implicit_euler(bad), Error);
  bad = IntegratorOptions{};
  bad.tolerance = -1.0;
  EXPECT_THROW(make_implicit_euler(bad), Error);
  try {
    integrator->step(sys, s, -2.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("h = -2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace animkit::cloth
