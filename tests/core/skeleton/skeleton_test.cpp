// Skeleton validation and forward kinematics against closed forms.
#include "skeleton/skeleton.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../common/error_messages.h"
#include "common/error.h"

namespace animkit {
namespace {

// A three-joint chain along x: root at (1,0,0), each child 1 m further along its parent's x axis.
Skeleton chain() {
  Skeleton s;
  s.add_joint("root", -1, Quat::Identity(), Vec3(1, 0, 0));
  s.add_joint("elbow", 0, Quat::Identity(), Vec3(1, 0, 0));
  s.add_joint("hand", 1, Quat::Identity(), Vec3(1, 0, 0));
  return s;
}

using test::message_of;

TEST(SkeletonTest, BindWorldPositionsOfAStraightChain) {
  const Skeleton s = chain();
  s.validate();
  const Transforms w = s.bind_world_transforms();
  ASSERT_EQ(w.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR((w[j].translation() - Vec3(j + 1.0, 0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR((w[j].linear() - Mat3::Identity()).norm(), 0.0, 1e-15);
  }
}

TEST(SkeletonTest, RotatingTheElbowMovesTheHandOnACircle) {
  const Skeleton s = chain();
  Pose p = s.bind_pose();
  for (double angle : {0.3, 1.0, 2.5}) {
    p.rotations[1] = Quat(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
    const Transforms w = s.world_transforms(p);
    // Closed form: the hand sits at elbow + (cos a, sin a, 0).
    EXPECT_NEAR((w[2].translation() - Vec3(2 + std::cos(angle), std::sin(angle), 0)).norm(), 0.0, 1e-14);
    EXPECT_NEAR((w[1].translation() - Vec3(2, 0, 0)).norm(), 0.0, 1e-15);
  }
}

TEST(SkeletonTest, FkComposesRotationsDownTheChain) {
  const Skeleton s = chain();
  Pose p = s.bind_pose();
  const Quat a(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const Quat b(Eigen::AngleAxisd(-0.9, Vec3(0, 1, 1).normalized()));
  p.rotations[0] = a;
  p.rotations[1] = b;
  const Transforms w = s.world_transforms(p);
  // Independent composition: hand = t0 + R_a (t1 + R_b t2).
  const Vec3 hand = Vec3(1, 0, 0) + a * (Vec3(1, 0, 0) + b * Vec3(1, 0, 0));
  EXPECT_NEAR((w[2].translation() - hand).norm(), 0.0, 1e-14);
  EXPECT_NEAR((w[2].linear() - (a * b).toRotationMatrix()).norm(), 0.0, 1e-14);
}

TEST(SkeletonTest, SkinningTransformsAreIdentityInTheBindPose) {
  const Skeleton s = chain();
  const Transforms bind = s.bind_world_transforms();
  const Transforms m = skinning_transforms(bind, bind);
  for (const Transform& t : m) EXPECT_NEAR((t.matrix() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-15);
}

TEST(SkeletonTest, ValidationNamesTheJoint) {
  Skeleton s = chain();
  s.parents[1] = 2;
  EXPECT_NE(message_of([&] { s.validate(); }).find("'elbow'"), std::string::npos);
  s = chain();
  s.bind_rotations[2] = Quat(2, 0, 0, 0);
  EXPECT_NE(message_of([&] { s.validate(); }).find("'hand'"), std::string::npos);
  s = chain();
  s.joint_names[2] = "root";
  EXPECT_NE(message_of([&] { s.validate(); }).find("joint 2"), std::string::npos);
  s = chain();
  s.parents.pop_back();
  EXPECT_NE(message_of([&] { s.validate(); }).find("parent indices"), std::string::npos);
  s = chain();
  Pose p = s.bind_pose();
  p.translations[1].x() = NAN;
  EXPECT_NE(message_of([&] { s.world_transforms(p); }).find("'elbow'"), std::string::npos);
  p = s.bind_pose();
  p.rotations.pop_back();
  EXPECT_NE(message_of([&] { s.world_transforms(p); }).find("rotations"), std::string::npos);
  EXPECT_NE(message_of([&] { s.joint_index("knee"); }).find("'knee'"), std::string::npos);
  EXPECT_EQ(s.joint_index("hand"), 2);
}

}  // namespace
}  // namespace animkit
