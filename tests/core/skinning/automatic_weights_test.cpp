// Automatic weights: the cotangent Laplacian against closed forms on a flat mesh, inverse-distance
// weights against the formula, bone heat weights on straight and bent cylinders (range, partition of
// unity, smoothness, weight one near the bone middles, rigid far ends).
#include <cmath>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "../common/error_messages.h"
#include "common/error.h"
#include "skinning/bone_heat_weights.h"
#include "skinning/bone_segments.h"
#include "skinning/cotangent_laplacian.h"
#include "skinning/distance_weights.h"
#include "skinning/dual_quaternion_skinning.h"
#include "skinning/linear_blend_skinning.h"
#include "skinning_test_meshes.h"

namespace animkit {
namespace {

using test::kPi;
using test::message_of;

// n by n grid on [0, 1]^2 (z = 0) with jittered interior vertices.
test::TriMesh jittered_grid(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  test::TriMesh m;
  m.points.resize(n * n, 3);
  const double h = 1.0 / (n - 1);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const bool interior = a > 0 && b > 0 && a < n - 1 && b < n - 1;
      m.points.row(a * n + b) << h * (b + (interior ? u(gen) : 0.0)), h * (a + (interior ? u(gen) : 0.0)), 0.0;
    }
  m.triangles.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int a = 0; a + 1 < n; ++a)
    for (int b = 0; b + 1 < n; ++b) {
      const int v = a * n + b;
      m.triangles.row(f++) << v, v + 1, v + n + 1;
      m.triangles.row(f++) << v, v + n + 1, v + n;
    }
  return m;
}

TEST(CotangentLaplacianTest, ReproducesLinearFunctionsAndTheDirichletEnergy) {
  const int n = 12;
  const test::TriMesh m = jittered_grid(n, 2u);
  Eigen::SparseMatrix<double> k;
  Eigen::VectorXd mass;
  cotangent_laplacian(m.points, m.triangles, k, mass);
  EXPECT_NEAR(mass.sum(), 1.0, 1e-14);  // area of the unit square
  EXPECT_LT((k * Eigen::VectorXd::Ones(n * n)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((Eigen::MatrixXd(k) - Eigen::MatrixXd(k).transpose()).cwiseAbs().maxCoeff(), 1e-15);
  // f = 2x - 3y: K f vanishes at interior vertices (linear precision), f^T K f = |grad f|^2 * area.
  const Eigen::VectorXd f = 2.0 * m.points.col(0) - 3.0 * m.points.col(1);
  const Eigen::VectorXd kf = k * f;
  for (int a = 1; a + 1 < n; ++a)
    for (int b = 1; b + 1 < n; ++b) EXPECT_NEAR(kf[a * n + b], 0.0, 1e-12);
  EXPECT_NEAR(f.dot(kf), 13.0, 1e-11);
  Triangles bad = m.triangles;
  bad(7, 2) = n * n;
  EXPECT_NE(message_of([&] { cotangent_laplacian(m.points, bad, k, mass); }).find("triangle 7"), std::string::npos);
}

TEST(InverseDistanceWeightsTest, MatchesTheFormula) {
  const Skeleton s = test::chain(3, 1.0);  // bones owned by joints 0, 1, 2; joint 3 is the tip
  std::mt19937 gen(8);
  std::uniform_real_distribution<double> u(-0.5, 3.5);
  Points p(300, 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) p.row(i) << u(gen), 0.3 * u(gen), 0.3 * u(gen);
  p.row(0) << 1.5, 0.0, 0.0;  // on bone 1
  const double falloff = 3.0;
  const SkinWeights w = inverse_distance_weights(p, s, 4, falloff);
  ASSERT_EQ(w.influences(), 4);
  EXPECT_EQ(w.indices(0, 0), 1);
  EXPECT_EQ(w.weights(0, 0), 1.0);
  for (Eigen::Index i = 1; i < p.rows(); ++i) {
    double d[3], total = 0.0;
    for (int j = 0; j < 3; ++j) {
      d[j] = point_segment_distance(p.row(i).transpose(), Vec3(j, 0, 0), Vec3(j + 1, 0, 0));
      total += std::pow(d[j], -falloff);
    }
    const Eigen::MatrixXd dense = dense_from_sparse(w, 4);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(dense(i, j), std::pow(d[j], -falloff) / total, 1e-14);
    EXPECT_EQ(dense(i, 3), 0.0);  // the tip owns no bone
  }
  // k = 1 gives the nearest bone.
  const SkinWeights w1 = inverse_distance_weights(p, s, 1, falloff);
  EXPECT_TRUE((w1.weights.array() == 1.0).all());
  EXPECT_NE(message_of([&] { inverse_distance_weights(p, s, 0); }).find("k = 0"), std::string::npos);
  EXPECT_NE(message_of([&] { inverse_distance_weights(p, s, 2, -1.0); }).find("falloff"), std::string::npos);
}

// Largest weight difference across an edge of the mesh, for joint j.
double max_edge_jump(const test::TriMesh& m, const Eigen::MatrixXd& dense, int j) {
  double jump = 0.0;
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      jump = std::max(jump, std::abs(dense(m.triangles(f, c), j) - dense(m.triangles(f, (c + 1) % 3), j)));
  return jump;
}

TEST(BoneHeatWeightsTest, StraightCylinderThreeBones) {
  const Skeleton s = test::chain(3, 1.0);
  const test::TriMesh cyl = test::cylinder(3.0, 0.15, 90, 24);
  HeatWeightsReport report;
  const SkinWeights w = bone_heat_weights(cyl.points, cyl.triangles, s, HeatWeightsOptions{}, &report);
  EXPECT_EQ(report.joints_solved, 3);
  EXPECT_EQ(report.invisible_vertices, 0);
  ASSERT_EQ(w.vertex_count(), cyl.points.rows());
  EXPECT_GE(w.weights.minCoeff(), 0.0);
  EXPECT_LE(w.weights.maxCoeff(), 1.0);
  EXPECT_LT((w.weights.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd dense = dense_from_sparse(w, 4);
  EXPECT_EQ(dense.col(3).cwiseAbs().maxCoeff(), 0.0);
  // Weight one near each bone's middle: the heat screens the other bones over a length of about
  // the radius d / sqrt(c), so the middle ring (0.5 m = 3.3 radii from the joints) keeps
  // 1 - O(exp(-3.3)) of its bone, and a thinner tube converges to exactly one.
  auto middle_weight = [](const test::TriMesh& m, const Eigen::MatrixXd& d, int j) {
    double lowest = 1.0;
    for (Eigen::Index i = 0; i < m.points.rows(); ++i)
      if (std::abs(m.points(i, 0) - (j + 0.5)) < 1e-9) lowest = std::min(lowest, d(i, j));
    return lowest;
  };
  const test::TriMesh thin = test::cylinder(3.0, 0.05, 90, 24);
  const Eigen::MatrixXd dense_thin = dense_from_sparse(bone_heat_weights(thin.points, thin.triangles, s), 4);
  for (int j = 0; j < 3; ++j) {
    EXPECT_GT(middle_weight(cyl, dense, j), 0.95) << "joint " << j;
    EXPECT_GT(middle_weight(thin, dense_thin, j), 0.999) << "joint " << j;
    EXPECT_GT(middle_weight(thin, dense_thin, j), middle_weight(cyl, dense, j)) << "joint " << j;
  }
  // Smooth: the weights change little across an edge (rigid nearest-bone weights jump by 1), and
  // monotonically along the axis across the joint at x = 1 (ring by ring, one vertex per ring).
  for (int j = 0; j < 3; ++j) EXPECT_LT(max_edge_jump(cyl, dense, j), 0.12) << "joint " << j;
  for (int a = 1; a <= 90; ++a) {
    const Eigen::Index v = a * 24, u = (a - 1) * 24;
    if (cyl.points(v, 0) >= 0.5 && cyl.points(v, 0) <= 1.5) {
      EXPECT_GE(dense(v, 1), dense(u, 1) - 1e-12) << "ring " << a;
    }
  }
  // Symmetry: weights at the joint x = 1 are one half each, to discretization accuracy.
  EXPECT_NEAR(dense(30 * 24, 0), 0.5, 0.02);
  EXPECT_NEAR(dense(30 * 24, 1), 0.5, 0.02);
  // Visibility off gives the same weights on this convex tube.
  HeatWeightsOptions no_vis;
  no_vis.visibility = false;
  const SkinWeights w2 = bone_heat_weights(cyl.points, cyl.triangles, s, no_vis);
  EXPECT_LT((dense_from_sparse(w2, 4) - dense).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(BoneHeatWeightsTest, StraightTubeMatchesTheScreenedPoissonClosedForm) {
  // On a tube of radius r around a two-bone chain, H = 1 / r^2 everywhere and the heat is uniform
  // around the tube, so -w'' + (w - p) / r^2 = 0 along x with p the nearest-bone indicator:
  // w0(x) = 1 - exp(-(1 - x) / r) / 2 before the joint, exp(-(x - 1) / r) / 2 after it.
  const double r = 0.15;
  const test::TriMesh tube = test::cylinder(2.0, r, 160, 32);
  const Eigen::MatrixXd dense = dense_from_sparse(bone_heat_weights(tube.points, tube.triangles, test::chain(2, 1.0)), 3);
  double err = 0.0;
  for (Eigen::Index i = 0; i < tube.points.rows() - 2; ++i) {
    const double x = tube.points(i, 0);
    if (x < 3 * r || x > 2.0 - 3 * r) continue;  // away from the caps
    const double w0 = x < 1.0 ? 1.0 - 0.5 * std::exp(-(1.0 - x) / r) : 0.5 * std::exp(-(x - 1.0) / r);
    err = std::max(err, std::abs(dense(i, 0) - w0));
  }
  EXPECT_LT(err, 0.01);
}

TEST(BoneHeatWeightsTest, BentTwoBoneCylinder) {
  // Bind pose bent by 90 degrees at the elbow: the straight cylinder bent by DQS with smooth
  // weights gives the bent bind mesh. Heat weights on it, then straightening by LBS, must bring
  // the far ends back to the straight cylinder rigidly.
  const test::TriMesh straight = test::cylinder(2.0, 0.15, 80, 24);
  Skeleton bent = test::chain(2, 1.0);
  bent.bind_rotations[1] = Quat(Eigen::AngleAxisd(kPi / 2.0, Vec3::UnitZ()));
  const Skeleton flat = test::chain(2, 1.0);
  Transforms to_bent = skinning_transforms(bent.bind_world_transforms(), flat.bind_world_transforms());
  const Points bent_points =
      dual_quaternion_skinning(straight.points, test::smooth_two_bone_weights(straight.points, 1.0, 0.3), to_bent);
  HeatWeightsReport report;
  const SkinWeights w = bone_heat_weights(bent_points, straight.triangles, bent, HeatWeightsOptions{}, &report);
  EXPECT_GE(w.weights.minCoeff(), 0.0);
  EXPECT_LT((w.weights.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd dense = dense_from_sparse(w, 3);
  // The bend changes the weights little: compare with the straight tube's closed form.
  for (Eigen::Index i = 0; i < straight.points.rows() - 2; ++i) {
    const double x = straight.points(i, 0);
    const double w0 = x < 1.0 ? 1.0 - 0.5 * std::exp(-(1.0 - x) / 0.15) : 0.5 * std::exp(-(x - 1.0) / 0.15);
    EXPECT_NEAR(dense(i, 0), w0, 0.05) << "vertex " << i;
    if (x < 0.5) {
      EXPECT_GT(dense(i, 0), 0.975) << "vertex " << i;
    }
    if (x > 1.5) {
      EXPECT_GT(dense(i, 1), 0.975) << "vertex " << i;
    }
  }
  // Pose the bent rig straight (elbow rotated by -90 degrees): the rigid ends return to the
  // straight tube up to the other bone's residual weight w times its displacement, which for a
  // 90-degree rotation about the z axis through the elbow e is sqrt(2) |(p - e)_xy|.
  const Transforms straighten = skinning_transforms(flat.bind_world_transforms(), bent.bind_world_transforms());
  const Points back = linear_blend_skinning(bent_points, w, straighten);
  const Vec3 elbow(1, 0, 0);
  for (Eigen::Index i = 0; i < straight.points.rows(); ++i) {
    const double x = straight.points(i, 0);
    if (x > 0.5 && x < 1.5) continue;
    const double other = x < 1.0 ? dense(i, 1) : dense(i, 0);
    const Vec3 arm = Vec3(bent_points.row(i).transpose()) - elbow;
    const double expected = other * std::sqrt(2.0) * arm.head<2>().norm();  // the rotation is about z
    EXPECT_NEAR((back.row(i) - straight.points.row(i)).norm(), expected, 1e-12) << "vertex " << i;
    EXPECT_LT(expected, 0.025 * 1.5);
  }
  for (int j = 0; j < 2; ++j) EXPECT_LT(max_edge_jump(straight, dense, j), 0.15);
}

TEST(BoneHeatWeightsTest, VisibilityIgnoresBonesBehindTheSurface) {
  // One tube of radius 0.3 around bone a; bone b runs parallel to it just outside, 0.15 m above
  // its top (y = 0.45). The top of the tube is nearer to b than to a, but b is hidden behind the
  // surface from the bottom half of the tube and from the vertices whose segment to b re-enters it.
  test::TriMesh a = test::cylinder(2.0, 0.3, 40, 16);
  Skeleton s;
  s.add_joint("a0", -1, Quat::Identity(), Vec3(0, 0, 0));
  s.add_joint("a1", 0, Quat::Identity(), Vec3(2, 0, 0));
  s.add_joint("b0", -1, Quat::Identity(), Vec3(0, 0.45, 0));
  s.add_joint("b1", 2, Quat::Identity(), Vec3(2, 0, 0));
  HeatWeightsReport vis, novis;
  const SkinWeights wv = bone_heat_weights(a.points, a.triangles, s, HeatWeightsOptions{}, &vis);
  HeatWeightsOptions off;
  off.visibility = false;
  const SkinWeights wn = bone_heat_weights(a.points, a.triangles, s, off, &novis);
  const Eigen::MatrixXd dv = dense_from_sparse(wv, 4), dn = dense_from_sparse(wn, 4);
  // Without visibility, the outside bone b (0.15 from the surface at y = 0.3) takes the top of the
  // tube; with visibility it is hidden from every vertex whose segment to it crosses the tube,
  // and the tube's own bone keeps most of the weight.
  double own_vis = 0.0, own_novis = 0.0;
  for (Eigen::Index i = 0; i < a.points.rows(); ++i) {
    own_vis += dv(i, 0);
    own_novis += dn(i, 0);
  }
  EXPECT_GT(own_vis, own_novis + 0.05 * a.points.rows());
  EXPECT_GE(dv.minCoeff(), 0.0);
  EXPECT_LT((dv.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-14);
}

}  // namespace
}  // namespace animkit
