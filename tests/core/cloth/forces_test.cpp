// Forces of a mass-spring System against independent references: a direct (scatter) evaluation of
// the lecture's spring formula, finite-difference gradients of the potentials and of the
// dissipation function, hand-computed aerodynamic forces, and thread-count independence.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <omp.h>

#include "cloth/forces.h"
#include "cloth/kernels_runs.h"
#include "common/error.h"
#include "cloth_test_scenes.h"
#include "hand_grid.h"

namespace animkit::cloth {
namespace {

// A random network of nv vertices and ns springs (with damping) near the unit cube.
Model random_network(int nv, int ns, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, nv - 1);
  Model m;
  m.x0.resize(nv, 3);
  m.v0.resize(nv, 3);
  m.mass.resize(nv);
  for (int i = 0; i < nv; ++i) {
    m.x0.row(i) << u(rng), u(rng), u(rng);
    m.v0.row(i) << u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5;
    m.mass[i] = 0.5 + u(rng);
  }
  for (int s = 0; s < ns; ++s) {
    int a = pick(rng), b = pick(rng);
    while (b == a) b = pick(rng);
    m.springs.add(a, b, 0.5 * u(rng), 10.0 + 100.0 * u(rng), u(rng),
                  static_cast<SpringType>(s % kSpringTypeCount));
  }
  return m;
}

// The lecture's formula evaluated spring by spring and scattered: f1 to a, f2 = -f1 to b.
Points reference_spring_forces(const Model& m, const Points& x, const Points& v) {
  Points f = Points::Zero(x.rows(), 3);
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const int a = m.springs.a[s], b = m.springs.b[s];
    const Vec3 d = x.row(a) - x.row(b);
    const Vec3 dv = v.row(a) - v.row(b);
    const double len = d.norm();
    if (len == 0.0) continue;
    const Vec3 f1 = -(m.springs.ks[s] * (len - m.springs.rest_length[s]) +
                      m.springs.kd[s] * dv.dot(d) / len) *
                    d / len;
    f.row(a) += f1.transpose();
    f.row(b) -= f1.transpose();
  }
  return f;
}

TEST(ClothForces, SpringForcesMatchTheLectureFormula) {
  const Model m = random_network(300, 1500, 1);
  const System system(m, ForceField{});
  Points f(m.x0.rows(), 3);
  system.spring_forces(m.x0, m.v0, f);
  const Points ref = reference_spring_forces(m, m.x0, m.v0);
  EXPECT_LT((f - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
  // Internal forces sum to zero (f2 = -f1 exactly; only the summation order differs).
  EXPECT_LT(f.colwise().sum().norm(), 1e-12 * f.cwiseAbs().sum());
}

// Central differences of a scalar function g of a #V by 3 array at `at`, #V by 3:
// (g(at + eps e_id) - g(at - eps e_id)) / (2 eps) for every entry (i, d).
template <typename G>
Points central_gradient(const Points& at, G&& g, double eps = 1e-6) {
  Points grad(at.rows(), 3);
  for (Eigen::Index i = 0; i < at.rows(); ++i) {
    for (int d = 0; d < 3; ++d) {
      Points plus = at, minus = at;
      plus(i, d) += eps;
      minus(i, d) -= eps;
      grad(i, d) = (g(plus) - g(minus)) / (2 * eps);
    }
  }
  return grad;
}

TEST(ClothForces, SpringForceIsMinusGradientOfPotential) {
  Model m = random_network(20, 60, 2);
  for (auto& kd : m.springs.kd) kd = 0.0;
  const System system(m, ForceField{Vec3(0.0, 0.0, -9.81)});
  Points f(m.x0.rows(), 3);
  system.forces(0.0, m.x0, Points::Zero(m.x0.rows(), 3), f);  // springs + gravity
  const Points grad = central_gradient(m.x0, [&](const Points& x) { return system.potentials(x).total(); });
  EXPECT_LT((f + grad).cwiseAbs().maxCoeff(), 1e-6 * f.cwiseAbs().maxCoeff());
}

TEST(ClothForces, DampingForceIsMinusGradientOfRayleighFunction) {
  // Spring damping and air damping derive from the Rayleigh function R(v) = dissipation_rate / 2:
  // f_damping = -dR/dv; and dissipation_rate = -f_damping . v.
  const Model m = random_network(20, 60, 3);
  ForceField field{Vec3::Zero()};
  field.air_damping = 0.7;
  const System system(m, field);
  const Points zero = Points::Zero(m.x0.rows(), 3);
  Points f_v(m.x0.rows(), 3), f_0(m.x0.rows(), 3);
  system.forces(0.0, m.x0, m.v0, f_v);
  system.forces(0.0, m.x0, zero, f_0);
  const Points damping = f_v - f_0;
  const Points grad =
      central_gradient(m.v0, [&](const Points& v) { return 0.5 * system.dissipation_rate(m.x0, v); });
  EXPECT_LT((damping + grad).cwiseAbs().maxCoeff(), 1e-6 * damping.cwiseAbs().maxCoeff());
  const double power = (damping.array() * m.v0.array()).sum();
  EXPECT_NEAR(system.dissipation_rate(m.x0, m.v0), -power, 1e-12 * std::abs(power));
  EXPECT_GT(system.dissipation_rate(m.x0, m.v0), 0.0);
}

TEST(ClothForces, PotentialsByTypeAndStrains) {
  Model m;
  m.x0.resize(3, 3);
  m.x0 << 0, 0, 0, 2, 0, 0, 0, 0, 3;
  m.v0 = Points::Zero(3, 3);
  m.mass = Eigen::Vector3d(1.0, 2.0, 3.0);
  m.springs.add(0, 1, 1.0, 10.0, 0.0, SpringType::Structural);  // l = 2, strain 1
  m.springs.add(0, 2, 4.0, 20.0, 0.0, SpringType::Shear);       // l = 3, strain -0.25
  m.springs.add(1, 2, 0.0, 30.0, 0.0, SpringType::Bend);        // l = sqrt(13), l0 = 0
  const System system(m, ForceField{Vec3(0.0, 0.0, -10.0)});
  const Potentials p = system.potentials(m.x0);
  EXPECT_DOUBLE_EQ(p.spring[0], 0.5 * 10.0 * 1.0);
  EXPECT_DOUBLE_EQ(p.spring[1], 0.5 * 20.0 * 1.0);
  EXPECT_DOUBLE_EQ(p.spring[2], 0.5 * 30.0 * 13.0);
  EXPECT_DOUBLE_EQ(p.gravity, 3.0 * 10.0 * 3.0);  // -sum m g.x = m3 * 10 * z3
  EXPECT_DOUBLE_EQ(system.max_strain(m.x0), 1.0);
  Eigen::VectorXd strain;
  system.strains(m.x0, strain);
  ASSERT_EQ(strain.size(), 3);
  EXPECT_DOUBLE_EQ(strain[0], 1.0);
  EXPECT_DOUBLE_EQ(strain[1], -0.25);
  EXPECT_EQ(strain[2], 0.0);
  Points bad = m.x0;
  bad(1, 0) = std::nan("");
  EXPECT_TRUE(std::isnan(system.max_strain(bad)));
}

TEST(ClothForces, ZeroLengthSpringHasNoForce) {
  Model m;
  m.x0 = Points::Zero(2, 3);
  m.v0 = Points::Zero(2, 3);
  m.v0(0, 0) = 1.0;
  m.mass = Eigen::Vector2d(1.0, 1.0);
  m.springs.add(0, 1, 0.3, 100.0, 5.0, SpringType::Structural);
  const System system(m, ForceField{Vec3::Zero()});
  Points f(2, 3);
  system.forces(0.0, m.x0, m.v0, f);
  EXPECT_TRUE(f.allFinite());
  EXPECT_EQ(f.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(std::isfinite(system.dissipation_rate(m.x0, m.v0)));
  EXPECT_DOUBLE_EQ(system.potentials(m.x0).spring[0], 0.5 * 100.0 * 0.09);
}

TEST(ClothForces, GravityAirDampingAndGusts) {
  Model m = random_network(5, 0, 4);
  ForceField field{Vec3(0.1, -0.2, -9.81)};
  field.air_damping = 0.3;
  field.wind = Vec3(2.0, 0.0, 1.0);
  field.gust_amplitude = 0.5;
  field.gust_frequency = 2.0;
  const System system(m, field);
  Points f(5, 3);
  system.external_forces(0.0, m.x0, m.v0, f);
  for (int i = 0; i < 5; ++i) {
    const Vec3 expected = m.mass[i] * field.gravity - 0.3 * m.mass[i] * m.v0.row(i).transpose();
    EXPECT_LT((f.row(i).transpose() - expected).norm(), 1e-14);
  }
  EXPECT_EQ(system.wind_power(0.0, m.x0, m.v0), 0.0);  // no triangles
  const double t = 0.1;
  const Vec3 w = field.wind_at(t);
  EXPECT_LT((w - field.wind * (1.0 + 0.5 * std::sin(2.0 * M_PI * 2.0 * t))).norm(), 1e-15);
  EXPECT_EQ(ForceField{}.wind_at(3.0), Vec3::Zero());
}

// One triangle in the plane z = 0 (legs 1 along x and y: area 1/2, normal +z), at rest.
Model one_triangle() {
  Model m;
  m.x0.resize(3, 3);
  m.x0 << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.v0 = Points::Zero(3, 3);
  m.mass = Eigen::Vector3d(1.0, 1.0, 1.0);
  m.triangles.resize(1, 3);
  m.triangles << 0, 1, 2;
  return m;
}

Vec3 total_wind(const System& system, const Points& x, const Points& v, double t = 0.0) {
  Points f(x.rows(), 3);
  system.external_forces(t, x, v, f);
  return f.colwise().sum().transpose();
}

TEST(ClothForces, WindDragAndLiftOnOneTriangle) {
  const double rho = 1.2, cd = 1.1, cl = 0.4, area = 0.5;
  ForceField field{Vec3::Zero()};
  field.air_density = rho;
  field.drag_coefficient = cd;
  field.lift_coefficient = cl;
  Model m = one_triangle();

  // Flow along the normal: pure drag 1/2 rho C_d A w^2, no lift, one third per corner.
  field.wind = Vec3(0.0, 0.0, 3.0);
  {
    const System system(m, field);
    Points f(3, 3);
    system.external_forces(0.0, m.x0, m.v0, f);
    const double drag = 0.5 * rho * cd * area * 9.0;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(f(i, 2), drag / 3.0, 1e-14);
      EXPECT_NEAR(f.row(i).head<2>().norm(), 0.0, 1e-14);
    }
  }
  // Flow at 45 degrees, u = (1, 0, 1): drag 1/2 rho C_d A (u.n)^2 n = 1/2 rho C_d A (0, 0, 1);
  // lift 1/2 rho C_l A |u|^2 cos sin = 1/2 rho C_l A along (-1, 0, 1)/sqrt(2), perpendicular to u.
  field.wind = Vec3(1.0, 0.0, 1.0);
  {
    const System system(m, field);
    const Vec3 f = total_wind(system, m.x0, m.v0);
    const Vec3 expected = 0.5 * rho * area * (cd * Vec3(0, 0, 1) + cl * Vec3(-1, 0, 1) / std::sqrt(2.0));
    EXPECT_LT((f - expected).norm(), 1e-14);
  }
  // Flow in the plane of the triangle: no force. Triangle moving with the wind: no force.
  field.wind = Vec3(2.0, 1.0, 0.0);
  {
    const System system(m, field);
    EXPECT_LT(total_wind(system, m.x0, m.v0).norm(), 1e-15);
    Points moving(3, 3);
    moving.rowwise() = field.wind.transpose();
    EXPECT_LT(total_wind(system, m.x0, moving).norm(), 1e-15);
  }
  // Orientation independence: the reversed triangle feels the same force.
  field.wind = Vec3(0.3, -1.0, 2.0);
  {
    const System system(m, field);
    Model flipped = one_triangle();
    flipped.triangles << 0, 2, 1;
    const System system_flipped(flipped, field);
    EXPECT_LT((total_wind(system, m.x0, m.v0) - total_wind(system_flipped, m.x0, m.v0)).norm(),
              1e-14);
  }
  // A triangle moving through still air feels drag opposing its normal velocity:
  // -1/2 rho C_d A |v_n| v_n.
  field.wind = Vec3::Zero();
  {
    const System system(m, field);
    Points v(3, 3);
    v.rowwise() = Vec3(0.0, 0.0, -2.0).transpose();
    const Vec3 f = total_wind(system, m.x0, v);
    EXPECT_LT((f - Vec3(0, 0, 0.5 * rho * cd * area * 4.0)).norm(), 1e-14);
  }
}

TEST(ClothForces, WindPowerIsForceTimesVelocity) {
  test::HandGrid g;
  Model m = test::hand_grid(g);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Eigen::Index i = 0; i < m.x0.rows(); ++i) {
    m.x0.row(i) += 0.03 * Eigen::RowVector3d(u(rng), u(rng), u(rng));
    m.v0.row(i) << u(rng), u(rng), u(rng);
  }
  ForceField field{Vec3::Zero()};
  field.wind = Vec3(3.0, 1.0, 2.0);
  field.drag_coefficient = 1.2;
  field.lift_coefficient = 0.6;
  field.gust_amplitude = 0.3;
  field.gust_frequency = 1.5;
  const System system(m, field);
  const double t = 0.37;
  Points f(m.x0.rows(), 3);
  system.external_forces(t, m.x0, m.v0, f);  // gravity 0, air damping 0: wind only
  const double power = (f.array() * m.v0.array()).sum();
  EXPECT_NEAR(system.wind_power(t, m.x0, m.v0), power, 1e-12 * std::abs(power));
  EXPECT_GT(std::abs(power), 1e-4);
}

TEST(ClothForces, IdenticalForOneAndTwoThreads) {
  // Large enough for the parallel paths (>= 1024 vertices, several reduction blocks).
  Model m = random_network(3000, 12000, 6);
  m.triangles.resize(2000, 3);
  for (int f = 0; f < 2000; ++f) m.triangles.row(f) << f, f + 1, f + 2;
  ForceField field;
  field.wind = Vec3(1.0, 2.0, 0.5);
  field.drag_coefficient = 1.0;
  field.lift_coefficient = 0.3;
  field.air_damping = 0.1;
  const System system(m, field);
  const int saved = omp_get_max_threads();
  Points f1(m.x0.rows(), 3), f2(m.x0.rows(), 3);
  omp_set_num_threads(1);
  system.forces(0.2, m.x0, m.v0, f1);
  const Potentials p1 = system.potentials(m.x0);
  const double d1 = system.dissipation_rate(m.x0, m.v0), w1 = system.wind_power(0.2, m.x0, m.v0);
  const double s1 = system.max_strain(m.x0);
  omp_set_num_threads(2);
  system.forces(0.2, m.x0, m.v0, f2);
  const Potentials p2 = system.potentials(m.x0);
  const double d2 = system.dissipation_rate(m.x0, m.v0), w2 = system.wind_power(0.2, m.x0, m.v0);
  const double s2 = system.max_strain(m.x0);
  omp_set_num_threads(saved);
  EXPECT_TRUE((f1.array() == f2.array()).all());
  EXPECT_EQ(p1.spring, p2.spring);
  EXPECT_EQ(p1.gravity, p2.gravity);
  EXPECT_EQ(d1, d2);
  EXPECT_EQ(w1, w2);
  EXPECT_EQ(s1, s2);
  // And the parallel gather still matches the serial scatter reference.
  Points springs(m.x0.rows(), 3);
  system.spring_forces(m.x0, m.v0, springs);
  const Points ref = reference_spring_forces(m, m.x0, m.v0);
  EXPECT_LT((springs - ref).cwiseAbs().maxCoeff(), 1e-12 * ref.cwiseAbs().maxCoeff());
}

// An irregular network (not a grid): a few hub vertices with hundreds of springs, a chain, random
// long-range springs, isolated vertices, zero-length springs and springs with kd = 0 or ks = 0;
// velocities random. nv and ns are above the parallel thresholds and ns is not a multiple of 4
// (a vectorized kernel's width), so parallel paths and remainder loops run.
Model irregular_network(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int nv = 5000;
  std::uniform_int_distribution<int> pick(0, nv - 1);
  Model m;
  m.x0.resize(nv, 3);
  m.v0.resize(nv, 3);
  m.mass.resize(nv);
  for (int i = 0; i < nv; ++i) {
    m.x0.row(i) << u(rng), u(rng), 0.3 * u(rng);
    m.v0.row(i) << u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5;
    m.mass[i] = 0.1 + u(rng);
  }
  m.x0.row(17) = m.x0.row(4000);  // vertices 17 and 4000 coincide: a zero-length spring below
  auto add = [&](int a, int b) {
    const double l = (m.x0.row(a) - m.x0.row(b)).norm();
    m.springs.add(a, b, l * (0.7 + 0.6 * u(rng)), 1.0 + 1000.0 * u(rng), u(rng) < 0.2 ? 0.0 : 5.0 * u(rng),
                  static_cast<SpringType>(m.springs.size() % kSpringTypeCount));
  };
  for (int hub : {3, 2500, 4999}) {
    for (int k = 0; k < 400; ++k) {
      int b = pick(rng);
      while (b == hub) b = pick(rng);
      add(hub, b);
    }
  }
  for (int i = 0; i + 1 < 4000; i += (i % 7 == 0 ? 2 : 1)) add(i, i + 1);  // a broken chain
  for (int s = 0; s < 9001; ++s) {
    const int a = pick(rng) % 4500;  // vertices 4500..4998 only meet hub 4999 (or nothing)
    int b = pick(rng) % 4500;
    while (b == a) b = pick(rng) % 4500;
    add(a, b);
  }
  add(17, 4000);
  m.springs.ks[5] = 0.0;
  return m;
}

// The lecture's damped spring, computed independently in long double and scattered spring by
// spring: f1 = -[ks (|p1 - p2| - l0) + kd (v1 - v2).(p1 - p2)/|p1 - p2|] (p1 - p2)/|p1 - p2| on
// the first end, f2 = -f1 on the second, nothing for a zero-length spring. scale[i] receives the
// sum of |f1| over the springs at vertex i (the size of the terms the force on i sums).
Points lecture_spring_forces_long_double(const Model& m, const Points& x, const Points& v,
                                         Eigen::VectorXd& scale) {
  scale = Eigen::VectorXd::Zero(x.rows());
  using Vec3L = Eigen::Matrix<long double, 3, 1>;
  Eigen::Matrix<long double, Eigen::Dynamic, 3> f =
      Eigen::Matrix<long double, Eigen::Dynamic, 3>::Zero(x.rows(), 3);
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const int a = m.springs.a[s], b = m.springs.b[s];
    const Vec3L p1 = x.row(a).transpose().cast<long double>(), p2 = x.row(b).transpose().cast<long double>();
    const Vec3L v1 = v.row(a).transpose().cast<long double>(), v2 = v.row(b).transpose().cast<long double>();
    const Vec3L d = p1 - p2;
    const long double len = d.norm();
    if (len == 0.0L) continue;
    const Vec3L n = d / len;
    const long double ks = m.springs.ks[s], kd = m.springs.kd[s], l0 = m.springs.rest_length[s];
    const Vec3L f1 = -(ks * (len - l0) + kd * (v1 - v2).dot(n)) * n;
    f.row(a) += f1.transpose();
    f.row(b) -= f1.transpose();
    scale[a] += static_cast<double>(f1.norm());
    scale[b] += static_cast<double>(f1.norm());
  }
  return f.cast<double>();
}

TEST(ClothForces, KernelMatchesLectureSpringOnIrregularNetwork) {
  const Model m = irregular_network(11);
  ASSERT_NE(m.springs.size() % 4, 0u);
  const System system(m, ForceField{});
  Eigen::VectorXd scale;
  const Points ref = lecture_spring_forces_long_double(m, m.x0, m.v0, scale);
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Points f(m.x0.rows(), 3);
    system.spring_forces(m.x0, m.v0, f);
    ASSERT_TRUE(f.allFinite()) << threads << " threads";
    // Per vertex, relative to the size of the spring forces it sums (the sums cancel).
    double worst = 0.0;
    for (Eigen::Index i = 0; i < f.rows(); ++i) {
      if (scale[i] == 0.0) {
        EXPECT_EQ(f.row(i).norm(), 0.0) << "vertex " << i;
        continue;
      }
      worst = std::max(worst, (f.row(i) - ref.row(i)).norm() / scale[i]);
    }
    EXPECT_LT(worst, 1e-12) << threads << " threads";
    EXPECT_GT(worst, 0.0);  // the reference is independent: it does round differently
    // The zero-length spring 17-4000 adds nothing: both ends see only their other springs.
    EXPECT_TRUE(f.row(4999).allFinite());
  }
  omp_set_num_threads(saved);
  // An isolated vertex (4500..4998 meet only hub 4999; find one that does not) has no force.
  std::vector<int> degree(static_cast<std::size_t>(m.x0.rows()), 0);
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    ++degree[static_cast<std::size_t>(m.springs.a[s])];
    ++degree[static_cast<std::size_t>(m.springs.b[s])];
  }
  int isolated = -1;
  for (int i = 4500; i < 4999 && isolated < 0; ++i) {
    if (degree[static_cast<std::size_t>(i)] == 0) isolated = i;
  }
  ASSERT_GE(isolated, 0);
  Points f(m.x0.rows(), 3);
  system.spring_forces(m.x0, m.v0, f);
  EXPECT_EQ(f.row(isolated).norm(), 0.0);
}

// A hand grid of nx by ny vertices (structural, shear and bend springs, damped) with perturbed
// positions and random velocities.
Model perturbed_grid(int nx, int ny, unsigned seed) {
  test::HandGrid g;
  g.nx = nx;
  g.ny = ny;
  g.spacing = 0.05;
  g.kd = 0.3;
  return test::jittered_grid(g, seed, 0.01);
}

// Largest |f_i - ref_i| / scale_i over vertices, scale_i = sum of |spring force| at i (long-double
// lecture reference) + |m_i g|; vertices with scale 0 must match exactly (else infinity).
double worst_relative(const Model& m, const Points& f, const Points& ref, double g) {
  Eigen::VectorXd scale;
  lecture_spring_forces_long_double(m, m.x0, m.v0, scale);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const double s = scale[i] + m.mass[i] * g;
    const double e = (f.row(i) - ref.row(i)).norm();
    if (s == 0.0) {
      if (e != 0.0) return std::numeric_limits<double>::infinity();
      continue;
    }
    worst = std::max(worst, e / s);
  }
  return worst;
}

TEST(ClothForces, RunKernelMatchesGatherKernel) {
  // Grids (one vertex part below 2048 vertices, two above) and an irregular network: forces()
  // through the spring runs against the per-vertex gather kernel, on 1 and 2 threads.
  ForceField field;
  field.air_damping = 0.2;
  const int saved = omp_get_max_threads();
  const Model models[] = {perturbed_grid(37, 23, 21), perturbed_grid(64, 40, 22), irregular_network(23)};
  for (int which = 0; which < 3; ++which) {
    const Model& m = models[which];
    const System system(m, field);
    const kernels::SpringPlan& plan = kernels::SystemAccess::plan(system);
    EXPECT_EQ(plan.perm.size() + plan.loose.size(), m.springs.size()) << which;
    if (which < 2) {
      EXPECT_GT(static_cast<double>(plan.run_springs), 0.95 * static_cast<double>(m.springs.size()))
          << which;  // the grid's springs go (almost all) through the vector kernel
    } else {
      EXPECT_FALSE(plan.loose.empty());
    }
    EXPECT_EQ(plan.parts, m.num_vertices() >= 2048 ? 2 : 1) << which;
    Points ref(m.x0.rows(), 3), ref_springs(m.x0.rows(), 3);
    kernels::SystemAccess::gather_forces(system, 0.0, m.x0, m.v0, ref, true);
    kernels::SystemAccess::gather_forces(system, 0.0, m.x0, m.v0, ref_springs, false);
    Points f[2], fs[2];
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Points& ft = f[threads - 1];
      Points& fst = fs[threads - 1];
      ft.resize(m.x0.rows(), 3);
      fst.resize(m.x0.rows(), 3);
      system.forces(0.0, m.x0, m.v0, ft);
      system.spring_forces(m.x0, m.v0, fst);
      EXPECT_LT(worst_relative(m, ft, ref, field.gravity.norm()), 1e-13) << which << ", " << threads;
      EXPECT_LT(worst_relative(m, fst, ref_springs, 0.0), 1e-13) << which << ", " << threads;
    }
    omp_set_num_threads(saved);
    EXPECT_TRUE((f[0].array() == f[1].array()).all()) << which;
    EXPECT_TRUE((fs[0].array() == fs[1].array()).all()) << which;
  }
}

TEST(ClothForces, SpringPlanInThreePartsCoversEverySpring) {
  // The 37 x 23 grid planned in 3 parts (runs cut at the part boundaries, crossing springs in
  // their own class): the classes' forces summed equal the gather kernel's spring forces, every
  // run lies inside its class, and each spring appears once.
  const Model m = perturbed_grid(37, 23, 24);
  const System system(m, ForceField{});
  const int nv = m.num_vertices();
  const kernels::SpringPlan plan = kernels::plan_springs(m.springs, nv, 3);
  ASSERT_EQ(plan.parts, 3);
  std::vector<int> seen(m.springs.size(), 0);
  for (int p : plan.perm) ++seen[static_cast<std::size_t>(p)];
  for (int p : plan.loose) ++seen[static_cast<std::size_t>(p)];
  for (std::size_t s = 0; s < seen.size(); ++s) ASSERT_EQ(seen[s], 1) << "spring " << s;
  for (int c = 0; c <= plan.parts; ++c) {
    for (int r = plan.run_offsets[static_cast<std::size_t>(c)]; r < plan.run_offsets[static_cast<std::size_t>(c) + 1]; ++r) {
      const kernels::SpringRun& run = plan.runs[static_cast<std::size_t>(r)];
      for (int k = 0; k < run.length; ++k) {
        const int s = plan.perm[static_cast<std::size_t>(run.first + k)];
        const int a = std::min(m.springs.a[static_cast<std::size_t>(s)], m.springs.b[static_cast<std::size_t>(s)]);
        const int b = std::max(m.springs.a[static_cast<std::size_t>(s)], m.springs.b[static_cast<std::size_t>(s)]);
        ASSERT_EQ(a, run.a + k);
        ASSERT_EQ(b, run.a + run.d + k);
        if (c < plan.parts) {
          EXPECT_GE(a, plan.part_begin[static_cast<std::size_t>(c)]);
          EXPECT_LT(b, plan.part_begin[static_cast<std::size_t>(c) + 1]);
        }
      }
    }
  }
  EXPECT_GT(plan.run_offsets[4] - plan.run_offsets[3], 0);  // some runs cross a boundary
  Points f = Points::Zero(nv, 3);
  kernels::Columns3 X, V;
  kernels::MutColumns3 F;
  for (int d = 0; d < 3; ++d) {
    X.c[d] = m.x0.col(d).data();
    V.c[d] = m.v0.col(d).data();
    F.c[d] = f.col(d).data();
  }
  for (int c = 0; c <= plan.parts; ++c) {
    const auto cs = static_cast<std::size_t>(c);
    const int q0 = plan.loose_offsets[cs];
    const kernels::ParamPointers lp{plan.loose_params.rest.data() + q0,
                                    plan.loose_params.ks.data() + q0,
                                    plan.loose_params.kd.data() + q0};
    kernels::add_run_forces(plan.runs.data() + plan.run_offsets[cs],
                            plan.run_offsets[cs + 1] - plan.run_offsets[cs],
                            kernels::pointers(plan.run_params), X, V, F);
    kernels::add_loose_forces(plan.loose.data() + q0, plan.loose_offsets[cs + 1] - q0, lp,
                              m.springs, X, V, F);
  }
  Points ref(nv, 3);
  kernels::SystemAccess::gather_forces(system, 0.0, m.x0, m.v0, ref, false);
  EXPECT_LT(worst_relative(m, f, ref, 0.0), 1e-13);
}

TEST(ClothForces, RefreshSpringsSeesParameterChanges) {
  // forces() reads a copy of the spring parameters in run order: in-place changes of the Model's
  // rest lengths, ks and kd take effect at refresh_springs() (the gather reference reads the
  // Model directly); adding a spring needs a new System.
  ForceField field;
  Model m = perturbed_grid(64, 40, 31);  // two vertex parts
  System system_mut(m, field);
  const System& system = system_mut;
  Points before(m.x0.rows(), 3), stale(m.x0.rows(), 3), fresh(m.x0.rows(), 3),
      ref(m.x0.rows(), 3);
  system.forces(0.0, m.x0, m.v0, before);
  auto uniform_runs = [&] {
    int count = 0;
    for (const kernels::SpringRun& r : kernels::SystemAccess::plan(system).runs) {
      count += r.uniform == (kernels::kUniformK | kernels::kUniformRest) ? 1 : 0;
    }
    return count;
  };
  const int uniform_before = uniform_runs();
  EXPECT_GT(uniform_before, 0);  // the kernel's broadcast path is exercised
  for (std::size_t s = 0; s < m.springs.size(); s += 7) {
    m.springs.ks[s] *= 1.5;
    m.springs.kd[s] += 0.2;
    m.springs.rest_length[s] *= 0.9;
  }
  system.forces(0.0, m.x0, m.v0, stale);
  EXPECT_TRUE((stale.array() == before.array()).all());  // the copy, as documented
  system_mut.refresh_springs();
  system.forces(0.0, m.x0, m.v0, fresh);
  kernels::SystemAccess::gather_forces(system, 0.0, m.x0, m.v0, ref, true);
  EXPECT_LT(worst_relative(m, fresh, ref, field.gravity.norm()), 1e-13);
  EXPECT_GT((fresh - before).norm(), 1e-3 * before.norm());  // the changes matter
  EXPECT_LT(uniform_runs(), uniform_before);
  m.springs.add(0, 5, 0.1, 1.0, 0.0, SpringType::Structural);
  try {
    system.forces(0.0, m.x0, m.v0, fresh);
    ADD_FAILURE() << "no throw after a spring was added";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("springs"), std::string::npos) << e.what();
  }
}

TEST(ClothForces, ForcesThenUpdatesEachVertexOnceWithCompleteForces) {
  // The update ranges of forces_then cover every vertex once; each sees its vertices' final
  // forces; writing x and v of its range (here: a shift) does not change any force. Grids with
  // one and two vertex parts, an irregular network (long springs, loose springs), 1 and 2 threads.
  ForceField field;
  field.air_damping = 0.3;
  const Model models[] = {perturbed_grid(37, 23, 41), perturbed_grid(64, 40, 42), irregular_network(43)};
  const int saved = omp_get_max_threads();
  for (int which = 0; which < 3; ++which) {
    const Model& m = models[which];
    const System system(m, field);
    const Eigen::Index nv = m.x0.rows();
    Points ref(nv, 3);
    system.forces(0.0, m.x0, m.v0, ref);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      struct Ctx {
        Points* x;
        Points* v;
        const Points* f;
        Points seen;
        std::vector<int> count;
      } ctx{nullptr, nullptr, nullptr, Points::Zero(nv, 3), std::vector<int>(static_cast<std::size_t>(nv), 0)};
      Points x = m.x0, v = m.v0, f(nv, 3);
      ctx.x = &x;
      ctx.v = &v;
      ctx.f = &f;
      auto update = [](void* p, int begin, int end) {
        Ctx& c = *static_cast<Ctx*>(p);
        for (int i = begin; i < end; ++i) {
          ++c.count[static_cast<std::size_t>(i)];
          c.seen.row(i) = c.f->row(i);
          c.x->row(i).array() += 1.0;
          c.v->row(i).array() -= 2.0;
        }
      };
      kernels::SystemAccess::forces_then(system, 0.0, x, v, f, update, &ctx);
      for (Eigen::Index i = 0; i < nv; ++i) ASSERT_EQ(ctx.count[static_cast<std::size_t>(i)], 1) << i;
      EXPECT_TRUE((ctx.seen.array() == ref.array()).all()) << which << ", " << threads;
      EXPECT_TRUE((f.array() == ref.array()).all()) << which << ", " << threads;
      EXPECT_TRUE((x.array() == m.x0.array() + 1.0).all());
      EXPECT_TRUE((v.array() == m.v0.array() - 2.0).all());
    }
  }
  omp_set_num_threads(saved);
}

TEST(ClothForces, InverseMassAndPinnedMask) {
  test::HandGrid g;
  const Model m = test::hand_grid(g);
  const System system(m, ForceField{});
  for (int i = 0; i < m.num_vertices(); ++i) {
    const bool pinned = i == m.pinned[0] || i == m.pinned[1];
    EXPECT_EQ(system.pinned_mask()[i], pinned ? 1 : 0);
    EXPECT_EQ(system.inverse_mass()[i], pinned ? 0.0 : 1.0 / m.mass[i]);
  }
}

TEST(ClothForces, BadFieldThrowsNamingIt) {
  const Model m = one_triangle();
  auto message = [&](const ForceField& f) {
    try {
      const System s(m, f);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  ForceField f;
  f.gravity[1] = std::nan("");
  EXPECT_NE(message(f).find("gravity"), std::string::npos);
  f = ForceField{};
  f.drag_coefficient = -1.0;
  EXPECT_NE(message(f).find("drag_coefficient"), std::string::npos);
  f = ForceField{};
  f.air_damping = std::nan("");
  EXPECT_NE(message(f).find("air_damping"), std::string::npos);
  f = ForceField{};
  f.air_density = -1.2;
  EXPECT_NE(message(f).find("air_density"), std::string::npos);
}

}  // namespace
}  // namespace animkit::cloth
