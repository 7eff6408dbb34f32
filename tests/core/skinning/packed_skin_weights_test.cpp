// LBS with packed weights (uint16 indices, float weights) against a direct double evaluation of the
// lecture's formula q_i = sum_j w_ij M_j p_i with the same float-rounded weights (double points: to
// the weights' rounding; float points, float arithmetic: to a few float roundings of the result),
// against the double-weight kernel, the identity pose, every dispatched influence count, and the
// packing's error messages.
#include "skinning/packed_skin_weights.h"
#include "skinning_test_meshes.h"

#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "../common/error_messages.h"
#include "common/error.h"

namespace animkit {
namespace {

using test::message_of;

struct Rig {
  RowPoints points;
  SkinWeights weights;
  Transforms m;
};

// `n` points in [-2, 2]^3, k random influences among `joints` random rigid (or affine) bone matrices.
Rig random_rig(int joints, Eigen::Index n, int k, unsigned seed, bool affine = false) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Rig r;
  r.points = RowPoints::NullaryExpr(n, 3, [&]() { return 2.0 * u(gen); });
  r.weights = test::random_skin_weights(gen, n, k, joints);
  for (int j = 0; j < joints; ++j) {
    Transform t = local_transform(Quat::UnitRandom(), Vec3(u(gen), u(gen), u(gen)));
    if (affine) t.linear() *= Eigen::Vector3d(1.0 + 0.3 * u(gen), 1.0, 1.0 - 0.2 * u(gen)).asDiagonal();
    r.m.push_back(t);
  }
  return r;
}

// q_i = sum_s w_s M_{j_s} p_i in double with the packed (float) weights, a plain loop.
RowPoints reference(const RowPoints& p, const PackedSkinWeights& w, const Transforms& m) {
  RowPoints q = RowPoints::Zero(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    for (int s = 0; s < w.influences; ++s) {
      const std::size_t at = static_cast<std::size_t>(i * w.influences + s);
      q.row(i) += static_cast<double>(w.weights[at]) * (m[w.indices[at]] * Vec3(p.row(i).transpose())).transpose();
    }
  return q;
}

TEST(PackedSkinWeights, EqualsTheFormulaWithTheRoundedWeightsForEveryInfluenceCount) {
  for (int k : {1, 2, 3, 4, 5, 6, 8}) {
    const Rig r = random_rig(40, 9000, k, 10 + static_cast<unsigned>(k), k == 5);
    const PackedSkinWeights w = pack_skin_weights(r.weights, 40);
    ASSERT_EQ(w.influences, k);
    ASSERT_EQ(w.vertices, 9000);
    RowPoints q(r.points.rows(), 3);
    linear_blend_skinning(r.points, w, r.m, q);
    // The packed weights of a row sum to one only within float rounding: the kernel's p + sum w (M - I) p
    // and the formula's sum w M p then differ by |1 - sum w| |p| <= k 2^-24 |p|.
    const double bound = 1e-14 + k * 6e-8 * 2.0 * std::sqrt(3.0);
    EXPECT_LE((q - reference(r.points, w, r.m)).cwiseAbs().maxCoeff(), bound) << "k = " << k;
  }
}

TEST(PackedSkinWeights, CloseToTheDoubleWeightKernelInFloatAndDouble) {
  const Rig r = random_rig(64, 20000, 4, 3);
  const PackedSkinWeights w = pack_skin_weights(r.weights, 64);
  RowPoints exact(r.points.rows(), 3), packed(r.points.rows(), 3);
  linear_blend_skinning(r.points, r.weights.indices, r.weights.weights, r.m, exact);
  linear_blend_skinning(r.points, w, r.m, packed);
  const double err = (exact - packed).cwiseAbs().maxCoeff();
  EXPECT_GT(err, 0.0);  // the weights were rounded
  EXPECT_LT(err, 1e-6);
  const RowPointsF pf = r.points.cast<float>();
  RowPointsF qf(pf.rows(), 3), qf_exact(pf.rows(), 3);
  linear_blend_skinning(pf, w, r.m, qf);
  linear_blend_skinning(pf, r.weights.indices, r.weights.weights, r.m, qf_exact);
  EXPECT_LT((qf.cast<double>() - qf_exact.cast<double>()).cwiseAbs().maxCoeff(), 2e-6);
  // Float points: against the formula in double on the same float points and rounded weights,
  // relative to the size of the result (points in [-2, 2]^3, translations in [-1, 1]^3).
  const RowPoints ref = reference(pf.cast<double>(), w, r.m);
  const double scale = ref.cwiseAbs().maxCoeff();
  EXPECT_LT((qf.cast<double>() - ref).cwiseAbs().maxCoeff(), 8 * 6e-8 * scale);
}

TEST(PackedSkinWeights, IdentityPoseReturnsTheBindPointsExactly) {
  Rig r = random_rig(10, 5000, 4, 5);
  for (Transform& t : r.m) t.setIdentity();
  const PackedSkinWeights w = pack_skin_weights(r.weights, 10);
  RowPoints q(r.points.rows(), 3);
  linear_blend_skinning(r.points, w, r.m, q);
  EXPECT_EQ(q, r.points);
  const RowPointsF pf = r.points.cast<float>();
  RowPointsF qf(pf.rows(), 3);
  linear_blend_skinning(pf, w, r.m, qf);
  EXPECT_EQ(qf, pf);
}

TEST(PackedSkinWeights, DualQuaternionSkinningOfFloatPointsMatchesTheDoubleKernel) {
  for (int k : {1, 3, 4, 5}) {
    const Rig r = random_rig(48, 12000, k, 40 + static_cast<unsigned>(k));
    const PackedSkinWeights w = pack_skin_weights(r.weights, 48);
    const RowPointsF pf = r.points.cast<float>();
    RowPointsF q(pf.rows(), 3);
    dual_quaternion_skinning(pf, w, r.m, q);
    // The double kernel on the same float points and float-rounded weights.
    SkinWeights rounded = r.weights;
    rounded.weights = r.weights.weights.cast<float>().cast<double>();
    RowPoints ref(pf.rows(), 3);
    dual_quaternion_skinning(RowPoints(pf.cast<double>()), rounded.indices, rounded.weights, r.m, ref);
    const double scale = ref.cwiseAbs().maxCoeff();
    EXPECT_LT((q.cast<double>() - ref).cwiseAbs().maxCoeff(), 16 * 6e-8 * scale) << "k = " << k;
  }
  // Identity pose: the bind points exactly.
  Rig r = random_rig(6, 5000, 4, 9);
  for (Transform& t : r.m) t.setIdentity();
  const RowPointsF pf = r.points.cast<float>();
  RowPointsF q(pf.rows(), 3);
  dual_quaternion_skinning(pf, pack_skin_weights(r.weights, 6), r.m, q);
  EXPECT_EQ(q, pf);
  // A non-rigid bone matrix is named.
  r.m[4].linear() *= 1.5;
  EXPECT_NE(message_of([&] { dual_quaternion_skinning(pf, pack_skin_weights(r.weights, 6), r.m, q); }).find("4"),
            std::string::npos);
}

TEST(PackedSkinWeights, ErrorsNameTheArrayVertexAndSize) {
  Rig r = random_rig(8, 20, 3, 7);
  r.weights.indices(13, 2) = 8;
  EXPECT_EQ(message_of([&] { pack_skin_weights(r.weights, 8); }),
            "SkinJointIndices: vertex 13 slot 2 names joint 8, outside [0, 8)");
  r.weights.indices(13, 2) = 0;
  r.weights.weights(4, 1) = std::nan("");
  EXPECT_EQ(message_of([&] { pack_skin_weights(r.weights, 8); }), "SkinWeights: vertex 4 slot 1 is nan");
  r.weights.weights(4, 1) = 0.5;
  EXPECT_NE(message_of([&] { pack_skin_weights(r.weights, 70000); }).find("joint_count 70000"), std::string::npos);
  const PackedSkinWeights w = pack_skin_weights(r.weights, 8);
  RowPoints q(20, 3);
  Transforms fewer(r.m.begin(), r.m.begin() + 7);
  EXPECT_EQ(message_of([&] { linear_blend_skinning(r.points, w, fewer, q); }),
            "linear_blend_skinning: 7 bone transforms for weights packed for 8 joints");
  RowPoints small(19, 3);
  EXPECT_EQ(message_of([&] { linear_blend_skinning(r.points, w, r.m, small); }),
            "linear_blend_skinning: output has 19 rows for 20 points");
}

}  // namespace
}  // namespace animkit
