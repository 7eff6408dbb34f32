// Weight checks and conversions: error messages name the array, vertex and slot; normalization;
// top-k selection of dense weights against a sort.
#include "skinning/skin_weights.h"

#include <algorithm>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "../common/error_messages.h"
#include "common/error.h"

namespace animkit {
namespace {

using test::message_of;

SkinWeights two_influences(int n) {
  SkinWeights w;
  w.indices = JointIndices(n, 2);
  w.weights = JointWeights(n, 2);
  for (int i = 0; i < n; ++i) {
    w.indices.row(i) << i % 3, (i + 1) % 3;
    w.weights.row(i) << 0.25, 0.75;
  }
  return w;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(SkinWeightsTest, ValidWeightsPassUnchanged) {
  SkinWeights w = two_influences(10);
  const SkinWeights before = w;
  const WeightCheckReport r = check_skin_weights(w, 10, 3, WeightPolicy::Strict);
  EXPECT_EQ(r.normalized_vertices, 0);
  EXPECT_EQ(r.max_sum_error, 0.0);
  EXPECT_EQ(w.weights, before.weights);
  validate_skin_weights(w.indices, w.weights, 10, 3);
}

TEST(SkinWeightsTest, NormalizeRescalesAndStrictRejects) {
  SkinWeights w = two_influences(10);
  w.weights.row(4) << 0.5, 1.5;
  w.weights.row(7) << -1e-9, 0.6;
  SkinWeights strict = w;
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(strict, 10, 3, WeightPolicy::Strict); }),
                       "SkinWeights: vertex 4 has weights summing to 2"));
  const WeightCheckReport r = check_skin_weights(w, 10, 3, WeightPolicy::Normalize);
  EXPECT_EQ(r.normalized_vertices, 2);
  EXPECT_EQ(r.clamped_weights, 1);
  EXPECT_NEAR(r.max_sum_error, 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(w.weights(4, 0), 0.25);
  EXPECT_DOUBLE_EQ(w.weights(4, 1), 0.75);
  EXPECT_EQ(w.weights(7, 0), 0.0);
  EXPECT_DOUBLE_EQ(w.weights(7, 1), 1.0);
}

TEST(SkinWeightsTest, ErrorsNameArrayVertexAndSlot) {
  SkinWeights w = two_influences(10);
  w.weights(3, 1) = -0.5;
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 10, 3); }), "SkinWeights: vertex 3 slot 1"));
  w = two_influences(10);
  w.indices(6, 0) = 3;
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 10, 3); }),
                       "SkinJointIndices: vertex 6 slot 0 names joint 3, outside [0, 3)"));
  w = two_influences(10);
  w.weights.row(2).setZero();
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 10, 3); }), "vertex 2 has weights summing to 0"));
  w = two_influences(10);
  w.weights(5, 0) = NAN;
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 10, 3); }), "vertex 5 slot 0"));
  w = two_influences(10);
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 11, 3); }), "SkinWeights: 10 tuples for a mesh of 11"));
  w.indices.conservativeResize(10, 1);
  EXPECT_TRUE(contains(message_of([&] { check_skin_weights(w, 10, 3); }), "SkinJointIndices has 1 components"));
}

TEST(SkinWeightsTest, SparseFromDenseKeepsTheLargestAndRenormalizes) {
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd dense(200, 9);
  for (Eigen::Index i = 0; i < dense.size(); ++i) dense(i) = u(gen) < 0.3 ? 0.0 : u(gen);
  dense.row(17).setZero();
  dense(17, 5) = 2.0;
  const SkinWeights w = sparse_from_dense(dense, 4);
  for (Eigen::Index i = 0; i < dense.rows(); ++i) {
    std::vector<double> row(dense.row(i).data(), dense.row(i).data() + 0);
    for (Eigen::Index j = 0; j < 9; ++j) row.push_back(dense(i, j));
    std::sort(row.begin(), row.end(), std::greater<double>());
    const double top = row[0] + row[1] + row[2] + row[3];
    for (int s = 0; s < 4; ++s) {
      if (row[s] == 0.0) {
        EXPECT_EQ(w.weights(i, s), 0.0);
        continue;
      }
      EXPECT_NEAR(w.weights(i, s), row[s] / top, 1e-15) << "vertex " << i << " slot " << s;
      EXPECT_EQ(dense(i, w.indices(i, s)), row[s]);
    }
    EXPECT_NEAR(w.weights.row(i).sum(), 1.0, 1e-15);
  }
  EXPECT_EQ(w.indices(17, 0), 5);
  EXPECT_EQ(w.weights(17, 0), 1.0);
  const Eigen::MatrixXd back = dense_from_sparse(w, 9);
  EXPECT_NEAR(back.rowwise().sum().maxCoeff(), 1.0, 1e-15);
  Eigen::MatrixXd bad = dense;
  bad(12, 3) = -0.1;
  EXPECT_TRUE(contains(message_of([&] { sparse_from_dense(bad, 4); }), "vertex 12 joint 3"));
}

}  // namespace
}  // namespace animkit
