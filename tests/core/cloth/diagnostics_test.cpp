// ElementDiagnostics: per-spring and per-triangle strain and energy density against hand-computed
// values and the closed form of a uniformly stretched grid.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "cloth/builders.h"
#include "cloth/diagnostics.h"
#include "common/error.h"

namespace {

using animkit::Points;
using animkit::cloth::ElementDiagnostics;
using animkit::cloth::Model;
using animkit::cloth::SpringType;

// Unit square (0,0) (1,0) (1,1) (0,1) split along 0-2; four structural edges (ks 100) and the
// diagonal as a shear spring (ks 50), plus a bend-like spring 1-3 across both triangles (ks 10).
Model unit_square() {
  Model m;
  m.x0.resize(4, 3);
  m.x0 << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.v0 = Points::Zero(4, 3);
  m.mass = Eigen::VectorXd::Constant(4, 0.25);
  m.triangles.resize(2, 3);
  m.triangles << 0, 1, 2, 0, 2, 3;
  m.springs.add(0, 1, 1.0, 100.0, 0.0, SpringType::Structural);
  m.springs.add(1, 2, 1.0, 100.0, 0.0, SpringType::Structural);
  m.springs.add(2, 3, 1.0, 100.0, 0.0, SpringType::Structural);
  m.springs.add(3, 0, 1.0, 100.0, 0.0, SpringType::Structural);
  m.springs.add(0, 2, std::sqrt(2.0), 50.0, 0.0, SpringType::Shear);
  m.springs.add(1, 3, std::sqrt(2.0), 10.0, 0.0, SpringType::Bend);
  return m;
}

TEST(ClothDiagnostics, SpringStrainAndDensityOfAStretchedSquare) {
  const Model m = unit_square();
  const ElementDiagnostics diag(m);
  Points x = m.x0;
  x.col(0) *= 1.1;  // stretch along x by 10 %
  Eigen::VectorXd strain, density;
  diag.springs(x, strain, density);
  ASSERT_EQ(strain.size(), 6);
  const double diagonal = std::sqrt(1.21 + 1.0);
  const double expected_strain[6] = {0.1, 0.0, 0.1, 0.0, diagonal / std::sqrt(2.0) - 1.0,
                                     diagonal / std::sqrt(2.0) - 1.0};
  const double ks[6] = {100, 100, 100, 100, 50, 10};
  const double l0[6] = {1, 1, 1, 1, std::sqrt(2.0), std::sqrt(2.0)};
  for (int s = 0; s < 6; ++s) {
    EXPECT_NEAR(strain[s], expected_strain[s], 1e-14) << "spring " << s;
    const double e = expected_strain[s] * l0[s];
    EXPECT_NEAR(density[s], 0.5 * ks[s] * e * e / l0[s], 1e-13) << "spring " << s;
  }
}

TEST(ClothDiagnostics, TriangleDensityIntegratesToTheElasticEnergy) {
  const Model m = unit_square();
  const ElementDiagnostics diag(m);
  Points x = m.x0;
  x.col(0) *= 1.1;
  Eigen::VectorXd strain, density;
  diag.triangles(x, strain, density);
  ASSERT_EQ(density.size(), 2);
  ASSERT_NEAR(diag.rest_areas()[0], 0.5, 1e-15);
  ASSERT_NEAR(diag.rest_areas()[1], 0.5, 1e-15);

  // Hand computation: spring energies, halves to the ends, rest areas A_0 = A_2 = 1, A_1 = A_3 = 1/2.
  const double d = std::sqrt(2.21) - std::sqrt(2.0);
  const double e_struct = 0.5 * 100 * 0.01, e_shear = 0.5 * 50 * d * d, e_bend = 0.5 * 10 * d * d;
  const double E0 = 0.5 * (e_struct + 0.0 + e_shear);  // springs 0-1, 3-0, 0-2
  const double E1 = 0.5 * (e_struct + 0.0 + e_bend);   // 0-1, 1-2, 1-3
  const double E2 = 0.5 * (0.0 + e_struct + e_shear);  // 1-2, 2-3, 0-2
  const double E3 = 0.5 * (e_struct + 0.0 + e_bend);   // 2-3, 3-0, 1-3
  EXPECT_NEAR(density[0], E0 / 1.0 + E1 / 0.5 + E2 / 1.0, 1e-13);
  EXPECT_NEAR(density[1], E0 / 1.0 + E2 / 1.0 + E3 / 0.5, 1e-13);
  const double total = 2 * e_struct + e_shear + e_bend;
  EXPECT_NEAR(density[0] * 0.5 + density[1] * 0.5, total, 1e-13);

  // Triangle strain: the edge spring of largest |strain| (the x edges, 0.1; not the bend spring,
  // which is no edge of either triangle).
  EXPECT_NEAR(strain[0], 0.1, 1e-14);
  EXPECT_NEAR(strain[1], 0.1, 1e-14);
}

TEST(ClothDiagnostics, TriangleStrainKeepsTheSignOfCompression) {
  const Model m = unit_square();
  const ElementDiagnostics diag(m);
  Points x = m.x0;
  x.col(1) *= 0.8;  // compress along y by 20 %
  Eigen::VectorXd strain, density;
  diag.triangles(x, strain, density);
  EXPECT_NEAR(strain[0], -0.2, 1e-14);
  EXPECT_NEAR(strain[1], -0.2, 1e-14);
  EXPECT_GT(density.minCoeff(), 0.0);
}

// The lecture grid (make_grid) of nx by ny vertices over width by height (m): undamped
// structural, shear and bend springs of ks 300, 200 and 40 N/m.
animkit::cloth::GridSpec grid_spec(int nx, int ny, double width, double height) {
  animkit::cloth::GridSpec spec;
  spec.nx = nx;
  spec.ny = ny;
  spec.width = width;
  spec.height = height;
  spec.springs.structural = {300.0, 0.0};
  spec.springs.shear = {200.0, 0.0};
  spec.springs.bend = {40.0, 0.0};
  return spec;
}

TEST(ClothDiagnostics, UniformlyScaledGridMatchesTheClosedForm) {
  const animkit::cloth::GridSpec spec = grid_spec(7, 5, 1.2, 0.8);
  const Model m = animkit::cloth::make_grid(spec);
  const ElementDiagnostics diag(m);
  const double stretch = 1.05;
  const Points x = m.x0 * stretch;  // every spring length scales by 1.05: strain 0.05 everywhere
  Eigen::VectorXd strain, density;
  diag.springs(x, strain, density);
  double expected_energy = 0.0;
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    EXPECT_NEAR(strain[static_cast<Eigen::Index>(s)], stretch - 1.0, 1e-13);
    const double e = (stretch - 1.0) * m.springs.rest_length[s];
    expected_energy += 0.5 * m.springs.ks[s] * e * e;
  }
  Eigen::VectorXd tstrain, tdensity;
  diag.triangles(x, tstrain, tdensity);
  ASSERT_EQ(tdensity.size(), m.triangles.rows());
  EXPECT_NEAR(tdensity.dot(diag.rest_areas()), expected_energy, 1e-12 * expected_energy);
  EXPECT_NEAR(diag.rest_areas().sum(), spec.width * spec.height, 1e-14);
  for (Eigen::Index t = 0; t < tstrain.size(); ++t) EXPECT_NEAR(tstrain[t], stretch - 1.0, 1e-13);
}

// A 41 x 33 grid (9,000+ springs: the passes run in parallel) with random stiffnesses and randomly
// displaced positions.
struct RandomCloth {
  Model model;
  Points x;
};

RandomCloth random_cloth(unsigned seed) {
  RandomCloth c{animkit::cloth::make_grid(grid_spec(41, 33, 1.0, 0.8)), {}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ks(10.0, 500.0), shift(-0.01, 0.01);
  for (double& k : c.model.springs.ks) k = ks(rng);
  c.x = c.model.x0;
  for (Eigen::Index i = 0; i < c.x.rows(); ++i)
    for (int d = 0; d < 3; ++d) c.x(i, d) += shift(rng);
  return c;
}

// The definitions of ElementDiagnostics::triangles evaluated directly: every spring's energy
// scattered to its ends in spring order, and every edge spring's strain recomputed per triangle.
void reference_triangles(const Model& m, const Points& x, Eigen::VectorXd& strain,
                         Eigen::VectorXd& density) {
  const Eigen::Index nv = x.rows(), nf = m.triangles.rows();
  Eigen::VectorXd area = Eigen::VectorXd::Zero(nv), energy = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index t = 0; t < nf; ++t) {
    const Eigen::Vector3d p0 = m.x0.row(m.triangles(t, 0)), p1 = m.x0.row(m.triangles(t, 1)),
                          p2 = m.x0.row(m.triangles(t, 2));
    const double a = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    for (int c = 0; c < 3; ++c) area[m.triangles(t, c)] += a;
  }
  std::multimap<std::pair<int, int>, std::size_t> by_pair;
  for (std::size_t s = 0; s < m.springs.size(); ++s)
    by_pair.emplace(std::minmax(m.springs.a[s], m.springs.b[s]), s);
  for (std::size_t s = 0; s < m.springs.size(); ++s) {
    const double e = (x.row(m.springs.a[s]) - x.row(m.springs.b[s])).norm() - m.springs.rest_length[s];
    energy[m.springs.a[s]] += 0.25 * m.springs.ks[s] * e * e;
    energy[m.springs.b[s]] += 0.25 * m.springs.ks[s] * e * e;
  }
  strain.resize(nf);
  density.resize(nf);
  for (Eigen::Index t = 0; t < nf; ++t) {
    double d = 0.0, worst = 0.0;
    for (int c = 0; c < 3; ++c) {
      const int i = m.triangles(t, c);
      if (area[i] > 0.0) d += energy[i] / area[i];
      const int j = m.triangles(t, (c + 1) % 3);
      const auto range = by_pair.equal_range(std::minmax(i, j));
      for (auto it = range.first; it != range.second; ++it) {
        const std::size_t s = it->second;
        const int a = m.springs.a[s], b = m.springs.b[s];
        const double l0 = m.springs.rest_length[s];
        const double value = ((x.row(a) - x.row(b)).norm() - l0) / l0;
        if (std::abs(value) > std::abs(worst)) worst = value;
      }
    }
    density[t] = d;
    strain[t] = worst;
  }
}

TEST(ClothDiagnostics, TrianglesMatchTheDirectFormulasOnARandomCloth) {
  const RandomCloth c = random_cloth(7);
  const ElementDiagnostics diag(c.model);
  Eigen::VectorXd ref_strain, ref_density;
  reference_triangles(c.model, c.x, ref_strain, ref_density);
  ASSERT_GT(ref_density.maxCoeff(), 0.0);
  Eigen::VectorXd strain, density;
  diag.triangles(c.x, strain, density);
  ASSERT_EQ(strain.size(), ref_strain.size());
  ASSERT_EQ(density.size(), ref_density.size());
  for (Eigen::Index t = 0; t < strain.size(); ++t) {
    EXPECT_NEAR(strain[t], ref_strain[t], 1e-15 + 1e-13 * std::abs(ref_strain[t])) << "triangle " << t;
    EXPECT_NEAR(density[t], ref_density[t], 1e-13 * ref_density[t]) << "triangle " << t;
  }
}

TEST(ClothDiagnostics, TrianglesAreBitwiseIndependentOfThreadsAndWorkspaceReuse) {
  const RandomCloth c = random_cloth(11), other = random_cloth(12);
  const ElementDiagnostics diag(c.model);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  Eigen::VectorXd strain1, density1;
  diag.triangles(c.x, strain1, density1);
  ElementDiagnostics::Workspace work;
  Eigen::VectorXd strain, density;
  for (int n : {2, 3, 4}) {
    omp_set_num_threads(n);
    // The workspace first holds another state's values: nothing of them may leak into the result.
    diag.triangles(other.x, strain, density, work);
    diag.triangles(c.x, strain, density, work);
    for (Eigen::Index t = 0; t < strain.size(); ++t) {
      ASSERT_EQ(strain[t], strain1[t]) << n << " threads, triangle " << t;
      ASSERT_EQ(density[t], density1[t]) << n << " threads, triangle " << t;
    }
  }
  omp_set_num_threads(threads);
}

TEST(ClothDiagnostics, ScalarAndVectorKernelsAgreeBitwise) {
  // Where the processor has AVX-512 this compares the two kernels; elsewhere both runs take the
  // scalar one. An 11 x 6 grid (66 vertices, 100 triangles) leaves partial blocks of 8.
  for (const unsigned seed : {3u, 4u}) {
    RandomCloth c = random_cloth(seed);
    const ElementDiagnostics diag(c.model);
    Eigen::VectorXd strain_best, density_best, strain_scalar, density_scalar;
    diag.triangles(c.x, strain_best, density_best);
    const bool previous = animkit::cloth::detail::diagnostics_use_scalar_kernels(true);
    diag.triangles(c.x, strain_scalar, density_scalar);
    animkit::cloth::detail::diagnostics_use_scalar_kernels(previous);
    for (Eigen::Index t = 0; t < strain_best.size(); ++t) {
      ASSERT_EQ(strain_best[t], strain_scalar[t]) << "seed " << seed << ", triangle " << t;
      ASSERT_EQ(density_best[t], density_scalar[t]) << "seed " << seed << ", triangle " << t;
    }
  }
  animkit::cloth::GridSpec spec;
  spec.nx = 11;
  spec.ny = 6;
  spec.springs.bend = {40.0, 0.0};
  const Model m = animkit::cloth::make_grid(spec);
  Points x = m.x0;
  x.col(0) *= 1.07;
  x.col(2) += 0.01 * x.col(1).cwiseProduct(x.col(1));
  const ElementDiagnostics diag(m);
  Eigen::VectorXd s1, d1, s2, d2;
  diag.triangles(x, s1, d1);
  const bool previous = animkit::cloth::detail::diagnostics_use_scalar_kernels(true);
  diag.triangles(x, s2, d2);
  animkit::cloth::detail::diagnostics_use_scalar_kernels(previous);
  ASSERT_GT(d1.maxCoeff(), 0.0);
  for (Eigen::Index t = 0; t < s1.size(); ++t) {
    ASSERT_EQ(s1[t], s2[t]) << "small grid, triangle " << t;
    ASSERT_EQ(d1[t], d2[t]) << "small grid, triangle " << t;
  }
}

TEST(ClothDiagnostics, RejectsPositionsOfTheWrongSize) {
  const Model m = unit_square();
  const ElementDiagnostics diag(m);
  Eigen::VectorXd strain, density;
  const Points wrong = Points::Zero(3, 3);
  EXPECT_THROW(diag.triangles(wrong, strain, density), animkit::Error);
  ElementDiagnostics::Workspace work;
  EXPECT_THROW(diag.triangles(wrong, strain, density, work), animkit::Error);
  EXPECT_THROW(diag.springs(wrong, strain, density), animkit::Error);
}

}  // namespace
