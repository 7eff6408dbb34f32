// Linear blend skinning against a direct loop over the lecture's formula, closed forms for rigid
// motions, the identity pose, normals against the inverse transpose, and error messages.
#include "skinning/linear_blend_skinning.h"

#include <random>

#include <gtest/gtest.h>

#include "../common/error_messages.h"
#include "common/error.h"
#include "skinning_test_meshes.h"

namespace animkit {
namespace {

using test::kPi;
using test::message_of;

// A random rig: a random tree of `joints` joints, a random pose, random points and k random
// influences per vertex (indices may repeat; weights positive, summing to one).
struct RandomRig {
  Skeleton skeleton;
  Pose pose;
  Points points;
  SkinWeights weights;
  Transforms m;
};

RandomRig random_rig(int joints, int vertices, int k, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomRig r;
  for (int j = 0; j < joints; ++j) {
    const int parent = j == 0 ? -1 : std::uniform_int_distribution<int>(0, j - 1)(gen);
    r.skeleton.add_joint("j" + std::to_string(j), parent, Quat::UnitRandom(), Vec3(u(gen), u(gen), u(gen)));
  }
  r.pose = r.skeleton.bind_pose();
  for (int j = 0; j < joints; ++j) {
    r.pose.rotations[j] = Quat::UnitRandom();
    r.pose.translations[j] += 0.3 * Vec3(u(gen), u(gen), u(gen));
  }
  r.points = Points::NullaryExpr(vertices, 3, [&]() { return 2.0 * u(gen); });
  r.weights = test::random_skin_weights(gen, vertices, k, joints);
  r.m = skinning_transforms(r.skeleton.world_transforms(r.pose), r.skeleton.bind_world_transforms());
  return r;
}

// q_i = sum_j w_ij M_j p_i, one term at a time with Eigen's transform product.
Points direct_lbs(const Points& p, const SkinWeights& w, const Transforms& m) {
  Points q = Points::Zero(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (Eigen::Index s = 0; s < w.influences(); ++s)
      q.row(i) += w.weights(i, s) * (m[w.indices(i, s)] * Vec3(p.row(i).transpose())).transpose();
  return q;
}

TEST(LinearBlendSkinningTest, MatchesTheDirectFormulaOnRandomRigs) {
  for (int k : {1, 2, 3, 4, 5, 8}) {
    const RandomRig r = random_rig(17, 5000, k, 100u + static_cast<unsigned>(k));
    const Points ref = direct_lbs(r.points, r.weights, r.m);
    const Points q = linear_blend_skinning(r.points, r.weights, r.m);
    EXPECT_LT((q - ref).cwiseAbs().maxCoeff(), 1e-12) << "k = " << k;
    // Row-major (VTK) layout, double and float.
    const RowPoints prow = r.points;
    RowPoints qrow(prow.rows(), 3);
    linear_blend_skinning(prow, r.weights.indices, r.weights.weights, r.m, qrow);
    EXPECT_LT((Points(qrow) - ref).cwiseAbs().maxCoeff(), 1e-12) << "k = " << k;
    const RowPointsF pf = prow.cast<float>();
    RowPointsF qf(pf.rows(), 3);
    linear_blend_skinning(pf, r.weights.indices, r.weights.weights, r.m, qf);
    EXPECT_LT((Points(qf.cast<double>()) - ref).cwiseAbs().maxCoeff(), 1e-5) << "k = " << k;
  }
}

TEST(LinearBlendSkinningTest, SparseEqualsDense) {
  const RandomRig r = random_rig(9, 2000, 4, 7u);
  const Eigen::MatrixXd dense = dense_from_sparse(r.weights, 9);
  const Points a = linear_blend_skinning_dense(r.points, dense, r.m);
  const Points b = linear_blend_skinning(r.points, r.weights, r.m);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearBlendSkinningTest, BindPoseReturnsTheBindMeshExactly) {
  RandomRig r = random_rig(12, 3000, 4, 11u);
  const Transforms bind = r.skeleton.bind_world_transforms();
  const Transforms m = skinning_transforms(r.skeleton.world_transforms(r.skeleton.bind_pose()), bind);
  const Points q = linear_blend_skinning(r.points, r.weights, m);
  EXPECT_EQ((q - r.points).cwiseAbs().maxCoeff(), 0.0);
  RowPoints prow = r.points, qrow(r.points.rows(), 3), nrow(r.points.rows(), 3), qn(r.points.rows(), 3);
  nrow = RowPoints::Constant(r.points.rows(), 3, 1.0 / std::sqrt(3.0));
  linear_blend_skinning(prow, nrow, r.weights.indices, r.weights.weights, m, qrow, qn);
  EXPECT_EQ((qrow - prow).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((qn - nrow).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LinearBlendSkinningTest, ASingleBoneRotationIsRigid) {
  // Chain of 2 bones; every vertex fully bound to joint 1 (the elbow at x = 1): rotating the elbow
  // by 60 degrees about z rotates the points rigidly about (1, 0, 0).
  const Skeleton s = test::chain(2, 1.0);
  Pose p = s.bind_pose();
  const double angle = kPi / 3.0;
  p.rotations[1] = Quat(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
  const Transforms m = skinning_transforms(s.world_transforms(p), s.bind_world_transforms());
  const test::TriMesh cyl = test::cylinder(2.0, 0.2, 10, 12);
  SkinWeights w;
  w.indices = JointIndices::Constant(cyl.points.rows(), 1, 1);
  w.weights = JointWeights::Ones(cyl.points.rows(), 1);
  const Points q = linear_blend_skinning(cyl.points, w, m);
  const Mat3 rz = Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix();
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Vec3 expected = Vec3(1, 0, 0) + rz * (Vec3(cyl.points.row(i).transpose()) - Vec3(1, 0, 0));
    EXPECT_LT((q.row(i).transpose() - expected).norm(), 1e-14);
  }
  // Pairwise distances are preserved (rigid motion).
  for (Eigen::Index i = 1; i < q.rows(); i += 17)
    EXPECT_NEAR((q.row(i) - q.row(0)).norm(), (cyl.points.row(i) - cyl.points.row(0)).norm(), 1e-13);
}

TEST(LinearBlendSkinningTest, NormalsFollowTheInverseTransposeOfTheBlend) {
  const RandomRig r = random_rig(6, 500, 3, 5u);
  Points n = Points::NullaryExpr(500, 3, [] { return 1.0; });
  std::mt19937 gen(3);
  std::normal_distribution<double> g;
  for (Eigen::Index i = 0; i < n.rows(); ++i) n.row(i) = Vec3(g(gen), g(gen), g(gen)).normalized().transpose();
  Points q(500, 3), qn(500, 3);
  linear_blend_skinning(r.points, n, r.weights.indices, r.weights.weights, r.m, q, qn);
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    Mat3 a = Mat3::Zero();
    for (Eigen::Index s = 0; s < 3; ++s) a += r.weights.weights(i, s) * r.m[r.weights.indices(i, s)].linear();
    const Vec3 expected = (a.inverse().transpose() * Vec3(n.row(i).transpose())).normalized();
    const double sign = a.determinant() > 0 ? 1.0 : -1.0;
    EXPECT_LT((qn.row(i).transpose() - sign * expected).norm(), 1e-10) << "vertex " << i;
  }
  const Points ref = direct_lbs(r.points, r.weights, r.m);
  EXPECT_LT((q - ref).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LinearBlendSkinningTest, ErrorsNameTheArrayAndVertex) {
  RandomRig r = random_rig(4, 20, 2, 1u);
  r.weights.indices(13, 1) = 4;
  EXPECT_NE(message_of([&] { linear_blend_skinning(r.points, r.weights, r.m); }).find("SkinJointIndices: vertex 13 slot 1"),
            std::string::npos);
  r.weights.indices(13, 1) = -2;
  EXPECT_NE(message_of([&] { linear_blend_skinning(r.points, r.weights, r.m); }).find("vertex 13"), std::string::npos);
  r = random_rig(4, 20, 2, 1u);
  SkinWeights short_w = r.weights;
  short_w.weights.conservativeResize(19, 2);
  EXPECT_NE(message_of([&] { linear_blend_skinning(r.points, short_w, r.m); }).find("SkinWeights: 19 tuples"),
            std::string::npos);
  EXPECT_NE(message_of([&] { linear_blend_skinning_dense(r.points, Eigen::MatrixXd::Zero(20, 3), r.m); }).find("columns"),
            std::string::npos);
}

}  // namespace
}  // namespace animkit
