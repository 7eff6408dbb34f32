#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../common/error_messages.h"
#include "blendshape/blend_shapes.h"
#include "common/error.h"

using animkit::BlendShapes;
using animkit::DeltaPrecision;
using animkit::test::message_of;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// Two points, three components: base and two targets small enough to blend by hand.
struct Tiny {
  MatrixXd base{2, 3}, t0{2, 3}, t1{2, 3};
  Tiny() {
    base << 0, 0, 0,   //
        1, 2, 3;
    t0 << 1, 0, 0,  //
        1, 2, 5;
    t1 << 0, 4, 0,  //
        -1, 2, 3;
  }
};

}  // namespace

TEST(BlendShapes, TinyBlendMatchesHandComputation) {
  Tiny m;
  for (DeltaPrecision p : {DeltaPrecision::Float, DeltaPrecision::Double}) {
    BlendShapes blend(m.base, {m.t0, m.t1}, {"jaw", "smile"}, p);
    // w = (0.5, -0.25): D0 = [[1,0,0],[0,0,2]], D1 = [[0,4,0],[-2,0,0]].
    // F = base + 0.5 D0 - 0.25 D1 = [[0.5,-1,0],[1.5,2,4]].
    const MatrixXd f = blend.evaluate(Eigen::Vector2d(0.5, -0.25));
    MatrixXd expected(2, 3);
    expected << 0.5, -1, 0,  //
        1.5, 2, 4;
    EXPECT_EQ(f.rows(), 2);
    EXPECT_EQ(f.cols(), 3);
    EXPECT_LT((f - expected).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(BlendShapes, ZeroWeightsGiveBaseAndUnitWeightGivesTarget) {
  Tiny m;
  BlendShapes blend(m.base, {m.t0, m.t1}, {}, DeltaPrecision::Double);
  EXPECT_EQ(blend.evaluate(Eigen::Vector2d(0, 0)), m.base);
  EXPECT_EQ(blend.evaluate(Eigen::Vector2d(1, 0)), m.t0);
  EXPECT_EQ(blend.evaluate(Eigen::Vector2d(0, 1)), m.t1);
  EXPECT_EQ(blend.target_name(0), "Target0");
  EXPECT_EQ(blend.target_name(1), "Target1");
}

TEST(BlendShapes, FlatVertexMajorLayoutAndFloatOutput) {
  // Vertex-major values (x0 y0 z0 x1 y1 z1), as VTK stores point arrays.
  VectorXd base(6), t0(6);
  base << 0, 0, 0, 1, 2, 3;
  t0 << 2, 0, 0, 1, 2, 7;
  BlendShapes blend(base, 3, 1);
  blend.set_target(0, Eigen::VectorXf(t0.cast<float>()), "open");
  EXPECT_EQ(blend.num_points(), 2);
  EXPECT_EQ(blend.components(), 3);
  EXPECT_EQ(blend.target_index("open"), 0);
  Eigen::VectorXf out(6);
  Eigen::VectorXd w(1);
  w << 0.25;
  blend.evaluate(w, out);
  Eigen::VectorXf expected(6);
  expected << 0.5f, 0, 0, 1, 2, 4;
  EXPECT_EQ(out, expected);
  // The matrix result has one row per point.
  const MatrixXd f = blend.evaluate(w);
  EXPECT_DOUBLE_EQ(f(1, 2), 4.0);
  EXPECT_DOUBLE_EQ(f(0, 0), 0.5);
}

TEST(BlendShapes, ManyBlocksMatchNaiveSumInBothPrecisions) {
  // 3001 points x 3 components spans several storage blocks, the last one partial.
  const Eigen::Index nv = 3001, nt = 7;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatrixXd base = MatrixXd::NullaryExpr(nv, 3, [&] { return 10.0 * u(rng); });
  std::vector<MatrixXd> targets;
  for (int t = 0; t < nt; ++t) targets.push_back(base + MatrixXd::NullaryExpr(nv, 3, [&] { return u(rng); }));
  VectorXd w(nt);
  w << 0.3, 0.0, -1.2, 0.7, 0.0, 0.0, 2.5;  // zeros in the middle and at the end of pairs
  MatrixXd reference = base;
  double scale = 0.0;
  for (int t = 0; t < nt; ++t) {
    reference += w[t] * (targets[t] - base);
    scale = std::max(scale, std::abs(w[t]) * (targets[t] - base).cwiseAbs().maxCoeff());
  }
  scale += base.cwiseAbs().maxCoeff();

  BlendShapes d(base, targets, {}, DeltaPrecision::Double);
  EXPECT_LT((d.evaluate(w) - reference).cwiseAbs().maxCoeff(), 1e-13 * scale);
  BlendShapes f(base, targets, {}, DeltaPrecision::Float);
  const double err = (f.evaluate(w) - reference).cwiseAbs().maxCoeff();
  EXPECT_LT(err, 1e-6 * scale);
  EXPECT_GT(err, 0.0);  // float storage does round the deltas
  // Stored deltas round-trip (exactly for double storage).
  EXPECT_EQ(d.delta(3), Eigen::Map<const VectorXd>((targets[3] - base).eval().data(), 3 * nv));
}

TEST(BlendShapes, EveryTargetPairingMatchesNaiveSum) {
  // All 2^5 zero patterns of 5 weights: the kernel's pairing of non-zero targets must not drop any.
  const Eigen::Index nv = 500, nt = 5;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  MatrixXd base = MatrixXd::NullaryExpr(nv, 2, [&] { return u(rng); });
  std::vector<MatrixXd> targets;
  for (int t = 0; t < nt; ++t) targets.push_back(MatrixXd::NullaryExpr(nv, 2, [&] { return u(rng); }));
  BlendShapes blend(base, targets, {}, DeltaPrecision::Double);
  for (int mask = 0; mask < 32; ++mask) {
    VectorXd w = VectorXd::Zero(nt);
    MatrixXd reference = base;
    for (int t = 0; t < nt; ++t) {
      if (mask & (1 << t)) {
        w[t] = 0.5 + t;
        reference += w[t] * (targets[t] - base);
      }
    }
    EXPECT_LT((blend.evaluate(w) - reference).cwiseAbs().maxCoeff(), 1e-13) << "mask " << mask;
  }
}

TEST(BlendShapes, PointCountMismatchNamesTargetAndCounts) {
  Tiny m;
  MatrixXd wrong(3, 3);
  wrong.setZero();
  const std::string msg = message_of([&] { BlendShapes(m.base, {m.t0, wrong}, {"jaw", "smile"}); });
  EXPECT_NE(msg.find("point count mismatch"), std::string::npos) << msg;
  EXPECT_NE(msg.find("target 1 (\"smile\") has 3 points, the base has 2"), std::string::npos) << msg;

  VectorXd base = VectorXd::Zero(6);
  BlendShapes flat(base, 3, 2);
  const std::string flat_msg = message_of([&] { flat.set_target(1, VectorXd::Zero(9), "brow"); });
  EXPECT_NE(flat_msg.find("target 1 (\"brow\") has 3 points, the base has 2"), std::string::npos) << flat_msg;
  const std::string odd_msg = message_of([&] { flat.set_target(0, VectorXd::Zero(7)); });
  EXPECT_NE(odd_msg.find("target 0 (\"Target0\") has 7 values"), std::string::npos) << odd_msg;
}

TEST(BlendShapes, ComponentMismatchNamesTarget) {
  Tiny m;
  MatrixXd two(2, 2);
  two.setZero();
  const std::string msg = message_of([&] { BlendShapes(m.base, {two}); });
  EXPECT_NE(msg.find("target 0 (\"Target0\") has 2 components per point, the base has 3"), std::string::npos)
      << msg;
}

TEST(BlendShapes, NonFiniteWeightNamesTargetAndValue) {
  Tiny m;
  BlendShapes blend(m.base, {m.t0, m.t1}, {"jaw", "smile"});
  const std::string msg =
      message_of([&] { blend.evaluate(Eigen::Vector2d(0.0, std::numeric_limits<double>::quiet_NaN())); });
  EXPECT_NE(msg.find("non-finite weight for target 1 (\"smile\"): nan"), std::string::npos) << msg;
  const std::string inf =
      message_of([&] { blend.evaluate(Eigen::Vector2d(std::numeric_limits<double>::infinity(), 0.0)); });
  EXPECT_NE(inf.find("non-finite weight for target 0 (\"jaw\"): inf"), std::string::npos) << inf;
  const std::string count = message_of([&] { blend.evaluate(Eigen::Vector3d(0, 0, 0)); });
  EXPECT_NE(count.find("3 weights given for 2 targets"), std::string::npos) << count;
  EXPECT_EQ(blend.check_weights(Eigen::Vector2d(0.0, 2.0)), 1);
}

TEST(BlendShapes, NoTargetsIsAnError) {
  Tiny m;
  const std::string msg = message_of([&] { BlendShapes(m.base, std::vector<MatrixXd>{}); });
  EXPECT_NE(msg.find("no targets"), std::string::npos) << msg;
  const std::string flat = message_of([&] { BlendShapes(VectorXd::Zero(3), 3, 0); });
  EXPECT_NE(flat.find("no targets"), std::string::npos) << flat;
}

TEST(BlendShapes, NonFiniteDeltaNamesTargetPointAndComponent) {
  Tiny m;
  MatrixXd bad = m.t1;
  bad(1, 2) = std::numeric_limits<double>::infinity();
  const std::string msg = message_of([&] { BlendShapes(m.base, {m.t0, bad}, {"jaw", "smile"}); });
  EXPECT_NE(msg.find("target 1 (\"smile\") has a non-finite value at point 1 component 2: inf"),
            std::string::npos)
      << msg;
  // Vertex-major numbering for the flat interface: value 4 is point 1, component 1.
  BlendShapes flat(VectorXd::Zero(6), 3, 1);
  VectorXd t = VectorXd::Zero(6);
  t[4] = std::numeric_limits<double>::quiet_NaN();
  const std::string flat_msg = message_of([&] { flat.set_target(0, t); });
  EXPECT_NE(flat_msg.find("non-finite value at point 1 component 1: nan"), std::string::npos) << flat_msg;
}

TEST(BlendShapes, UnsetTargetAndUnknownNameAreErrors) {
  BlendShapes flat(VectorXd::Zero(3), 3, 2);
  flat.set_target(0, VectorXd::Ones(3), "a");
  const std::string unset = message_of([&] { flat.evaluate(Eigen::Vector2d(1, 0)); });
  EXPECT_NE(unset.find("target 1 was never set"), std::string::npos) << unset;
  const std::string unknown = message_of([&] { flat.target_index("b"); });
  EXPECT_NE(unknown.find("no target named \"b\" (targets: \"a\", \"Target1\")"), std::string::npos) << unknown;
}
