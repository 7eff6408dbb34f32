#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "kinematics/euler.h"
#include "kinematics/inverse_kinematics.h"

using animkit::IkMethod;
using animkit::IkOptions;
using animkit::IkResult;
using animkit::IkStatus;
using animkit::IkTarget;
using animkit::Pose;
using animkit::Quat;
using animkit::Skeleton;
using animkit::Vec3;

namespace {

const IkMethod kMethods[] = {IkMethod::CCD, IkMethod::FABRIK, IkMethod::DampedLeastSquares,
                             IkMethod::JacobianTranspose};

/// A chain of `bones` bones of length `length` along +x from the origin: joints 0 (root) .. bones.
Skeleton chain(int bones, double length = 1.0) {
  Skeleton s;
  s.add_joint("j0", -1);
  for (int i = 1; i <= bones; ++i) s.add_joint("j" + std::to_string(i), i - 1, Quat::Identity(), Vec3(length, 0, 0));
  return s;
}

/// A tree: root -> spine -> two arms of three bones each (tips 5 and 8).
Skeleton tree() {
  Skeleton s;
  s.add_joint("root", -1);
  s.add_joint("spine", 0, Quat::Identity(), Vec3(0, 1, 0));
  s.add_joint("l1", 1, Quat::Identity(), Vec3(0.5, 0.2, 0));
  s.add_joint("l2", 2, Quat::Identity(), Vec3(0.8, 0, 0));
  s.add_joint("l3", 3, Quat::Identity(), Vec3(0.7, 0, 0));
  s.add_joint("l4", 4, Quat::Identity(), Vec3(0.3, 0, 0));
  s.add_joint("r1", 1, Quat::Identity(), Vec3(-0.5, 0.2, 0));
  s.add_joint("r2", 6, Quat::Identity(), Vec3(-0.8, 0, 0));
  s.add_joint("r3", 7, Quat::Identity(), Vec3(-0.7, 0, 0));
  return s;
}

Quat random_rotation(std::mt19937& rng, double max_angle) {
  std::uniform_real_distribution<double> u(-max_angle, max_angle);
  return animkit::euler_to_quaternion(animkit::kEulerXYZ, Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

/// A random pose of the bind skeleton with every non-root joint rotated by up to `max_angle`.
Pose random_pose(const Skeleton& s, std::mt19937& rng, double max_angle) {
  Pose p = s.bind_pose();
  for (int j = 1; j < s.joint_count(); ++j) p.rotations[j] = random_rotation(rng, max_angle);
  return p;
}

Vec3 world_position(const Skeleton& s, const Pose& p, int joint) {
  return s.world_transforms(p)[joint].translation();
}

}  // namespace

TEST(InverseKinematics, EveryMethodReachesReachableTargets) {
  const Skeleton s = chain(7, 0.3);
  std::mt19937 rng(11);
  for (IkMethod m : kMethods) {
    for (int trial = 0; trial < 5; ++trial) {
      const Pose goal = random_pose(s, rng, 0.6);
      const IkTarget t{7, world_position(s, goal, 7)};
      IkOptions o;
      o.method = m;
      o.tolerance = 1e-6;
      o.max_iterations = m == IkMethod::JacobianTranspose ? 20000 : 2000;
      o.stall_iterations = 1000;
      const IkResult r = animkit::solve_ik(s, s.bind_pose(), {t}, o);
      EXPECT_EQ(r.status, IkStatus::Converged) << animkit::ik_method_name(m) << " trial " << trial << " error "
                                               << r.error << " after " << r.iterations;
      EXPECT_LE(r.error, 1e-6);
      EXPECT_GT(r.iterations, 0);
      // Independent check of the reported error: FK of the returned pose.
      EXPECT_NEAR((world_position(s, r.pose, 7) - t.position).norm(), r.error, 1e-12);
      EXPECT_TRUE(r.reachable[0]);
      // Bone lengths are untouched.
      for (int j = 0; j < s.joint_count(); ++j) EXPECT_EQ(r.pose.translations[j], s.bind_translations[j]);
    }
  }
}

TEST(InverseKinematics, UnreachableTargetGivesStraightChainPointingAtIt) {
  const Skeleton s = chain(7, 0.3);
  const Vec3 target(1.0, 2.0, -1.5);  // 2.69 m away, the chain is 2.1 m long
  const Vec3 dir = target.normalized();
  std::mt19937 rng(3);
  for (IkMethod m : kMethods) {
    IkOptions o;
    o.method = m;
    const IkResult r = animkit::solve_ik(s, random_pose(s, rng, 0.5), {IkTarget{7, target}}, o);
    EXPECT_EQ(r.status, IkStatus::Unreachable) << animkit::ik_method_name(m);
    EXPECT_FALSE(r.reachable[0]);
    EXPECT_NEAR(r.error, target.norm() - 2.1, 1e-12);
    const animkit::Transforms w = s.world_transforms(r.pose);
    for (int j = 0; j <= 7; ++j)
      EXPECT_LT((w[j].translation() - dir * (0.3 * j)).norm(), 1e-12) << animkit::ik_method_name(m) << " joint " << j;
  }
}

/// Options of a limited solve that should converge: tolerance 1e-5, stalled after 2000 iterations
/// without progress, at most 3000 iterations (20000 for the slower Jacobian transpose).
IkOptions converging_options(IkMethod m, const std::vector<animkit::JointLimit>& limits) {
  IkOptions o;
  o.method = m;
  o.limits = limits;
  o.tolerance = 1e-5;
  o.max_iterations = m == IkMethod::JacobianTranspose ? 20000 : 3000;
  o.stall_iterations = 2000;
  return o;
}

/// Expects every joint rotation of `pose` (solved by method m) to satisfy its limit in `limits`.
void expect_within_limits(const Skeleton& s, const std::vector<animkit::JointLimit>& limits, const Pose& pose,
                          IkMethod m) {
  for (int j = 0; j < s.joint_count(); ++j)
    EXPECT_TRUE(animkit::satisfies_joint_limit(limits[j], s.bind_rotations[j], pose.rotations[j]))
        << animkit::ik_method_name(m) << " joint " << j;
}

TEST(InverseKinematics, EulerLimitsAreRespected) {
  const Skeleton s = chain(5, 0.4);
  std::vector<animkit::JointLimit> limits(s.joint_count(), animkit::JointLimit::euler(
      animkit::kEulerXYZ, Eigen::Vector3d::Constant(-0.35), Eigen::Vector3d::Constant(0.35)));
  std::mt19937 rng(5);
  for (IkMethod m : kMethods) {
    // A target reachable within the limits: FK of a pose inside them.
    Pose goal = s.bind_pose();
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int j = 1; j < 5; ++j)
      goal.rotations[j] = animkit::euler_to_quaternion(animkit::kEulerXYZ, Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const IkOptions o = converging_options(m, limits);
    const IkResult r = animkit::solve_ik(s, s.bind_pose(), {IkTarget{5, world_position(s, goal, 5)}}, o);
    EXPECT_EQ(r.status, IkStatus::Converged) << animkit::ik_method_name(m) << " error " << r.error;
    expect_within_limits(s, limits, r.pose, m);
  }
  // A target that needs more bend than the limits allow: the limits still hold, and the solver says
  // it did not converge. Without limits the same solve bends joints beyond them.
  const IkTarget curl{5, Vec3(0.4, 0.8, 0.0)};
  for (IkMethod m : kMethods) {
    IkOptions o;
    o.method = m;
    o.limits = limits;
    o.max_iterations = 300;
    const IkResult r = animkit::solve_ik(s, s.bind_pose(), {curl}, o);
    EXPECT_NE(r.status, IkStatus::Converged) << animkit::ik_method_name(m);
    EXPECT_TRUE(r.status == IkStatus::Stalled || r.status == IkStatus::MaxIterations);
    EXPECT_GT(r.error, 0.05);
    expect_within_limits(s, limits, r.pose, m);
    IkOptions free = o;
    free.limits.clear();
    free.max_iterations = 5000;
    free.stall_iterations = 2000;
    const IkResult rf = animkit::solve_ik(s, s.bind_pose(), {curl}, free);
    EXPECT_LT(rf.error, 1e-5) << animkit::ik_method_name(m);
    bool violates = false;
    for (int j = 0; j < s.joint_count(); ++j)
      violates = violates || !animkit::satisfies_joint_limit(limits[j], s.bind_rotations[j], rf.pose.rotations[j]);
    EXPECT_TRUE(violates) << animkit::ik_method_name(m);
  }
}

TEST(InverseKinematics, ConeLimitsAreRespected) {
  const Skeleton s = chain(4, 0.5);
  std::vector<animkit::JointLimit> limits(s.joint_count(), animkit::JointLimit::cone(Vec3::UnitX(), 0.4, -0.2, 0.2));
  // Target: FK of a pose inside the limits (swing up to 0.35 rad, twist up to 0.15 rad per joint).
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose goal = s.bind_pose();
  for (int j = 0; j < 4; ++j) {
    const Vec3 swing_axis = Vec3(0, u(rng), u(rng)).normalized();
    goal.rotations[j] = Quat(Eigen::AngleAxisd(0.35 * std::abs(u(rng)), swing_axis)) *
                        Quat(Eigen::AngleAxisd(0.15 * u(rng), Vec3::UnitX()));
  }
  const IkTarget t{4, world_position(s, goal, 4)};
  for (IkMethod m : kMethods) {
    const IkOptions o = converging_options(m, limits);
    const IkResult r = animkit::solve_ik(s, s.bind_pose(), {t}, o);
    expect_within_limits(s, limits, r.pose, m);
    EXPECT_EQ(r.status, IkStatus::Converged) << animkit::ik_method_name(m) << " error " << r.error;
  }
}

TEST(InverseKinematics, SeveralEffectorsAtOnce) {
  const Skeleton s = tree();
  std::mt19937 rng(17);
  for (IkMethod m : kMethods) {
    for (int trial = 0; trial < 3; ++trial) {
      const Pose goal = random_pose(s, rng, 0.5);
      const std::vector<IkTarget> targets{{5, world_position(s, goal, 5)}, {8, world_position(s, goal, 8)}};
      IkOptions o;
      o.method = m;
      o.tolerance = 1e-6;
      o.max_iterations = m == IkMethod::JacobianTranspose ? 30000 : 3000;
      o.stall_iterations = 2000;
      const IkResult r = animkit::solve_ik(s, s.bind_pose(), targets, o);
      EXPECT_EQ(r.status, IkStatus::Converged) << animkit::ik_method_name(m) << " trial " << trial << " errors "
                                               << r.target_errors[0] << " " << r.target_errors[1];
      EXPECT_LT((world_position(s, r.pose, 5) - targets[0].position).norm(), 1e-6);
      EXPECT_LT((world_position(s, r.pose, 8) - targets[1].position).norm(), 1e-6);
      EXPECT_EQ(r.target_errors.size(), 2u);
    }
  }
}

TEST(InverseKinematics, ChainRootLimitsWhatMoves) {
  const Skeleton s = tree();
  std::mt19937 rng(23);
  const Pose goal = random_pose(s, rng, 0.4);
  Pose start = s.bind_pose();
  IkTarget t{5, world_position(s, goal, 5)};
  t.chain_root = 2;  // only l1..l4 move; the target is generally out of that sub-chain's reach
  const IkResult r = animkit::solve_ik(s, start, {t}, {});
  for (int j : {0, 1, 6, 7, 8}) EXPECT_EQ(r.pose.rotations[j].coeffs(), start.rotations[j].coeffs()) << j;
}

TEST(InverseKinematics, OrientationTargetWithJacobianMethods) {
  const Skeleton s = chain(6, 0.3);
  std::mt19937 rng(29);
  const Pose goal = random_pose(s, rng, 0.5);
  const animkit::Transforms w = s.world_transforms(goal);
  IkTarget t{6, w[6].translation()};
  t.has_orientation = true;
  t.orientation = Quat(w[6].rotation());
  IkOptions o;
  o.method = IkMethod::DampedLeastSquares;
  o.max_iterations = 500;
  const IkResult r = animkit::solve_ik(s, s.bind_pose(), {t}, o);
  EXPECT_EQ(r.status, IkStatus::Converged) << r.error << " " << r.orientation_error;
  const animkit::Transforms got = s.world_transforms(r.pose);
  EXPECT_LT((got[6].translation() - t.position).norm(), 1e-6);
  EXPECT_LT(Quat(got[6].rotation()).angularDistance(t.orientation), 1e-6);
  o.method = IkMethod::CCD;
  try {
    animkit::solve_ik(s, s.bind_pose(), {t}, o);
    FAIL() << "no error";
  } catch (const animkit::Error& e) {
    EXPECT_NE(std::string(e.what()).find("orientation targets need the Jacobian methods"), std::string::npos);
  }
}

TEST(InverseKinematics, ReportsMaxIterations) {
  const Skeleton s = chain(7, 0.3);
  IkOptions o;
  o.method = IkMethod::CCD;
  o.max_iterations = 1;
  const IkResult r = animkit::solve_ik(s, s.bind_pose(), {IkTarget{7, Vec3(0.3, 1.2, 0.5)}}, o);
  EXPECT_EQ(r.status, IkStatus::MaxIterations);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_GT(r.error, 1e-6);
  EXPECT_STREQ(animkit::ik_status_name(r.status), "MaxIterations");
}

TEST(InverseKinematics, BadInputsAreNamed) {
  const Skeleton s = chain(3);
  auto message = [&](const std::vector<IkTarget>& t, const IkOptions& o) -> std::string {
    try {
      animkit::solve_ik(s, s.bind_pose(), t, o);
    } catch (const animkit::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({}, {}).find("no targets"), std::string::npos);
  EXPECT_NE(message({IkTarget{9, Vec3::Zero()}}, {}).find("effector 9 is not a joint index in [0, 4)"),
            std::string::npos);
  EXPECT_NE(message({IkTarget{0, Vec3::Zero()}}, {}).find("effector 0 'j0' is a root"), std::string::npos);
  IkTarget bad_root{2, Vec3::Zero()};
  bad_root.chain_root = 3;
  EXPECT_NE(message({bad_root}, {}).find("chain_root 3 'j3' is not an ancestor of the effector 2 'j2'"),
            std::string::npos);
  EXPECT_NE(message({IkTarget{3, Vec3(NAN, 0, 0)}}, {}).find("is not finite"), std::string::npos);
  IkOptions o;
  o.limits.resize(2);
  EXPECT_NE(message({IkTarget{3, Vec3::Zero()}}, o).find("2 joint limits for a skeleton of 4 joints"),
            std::string::npos);
  IkOptions d;
  d.damping = 0;
  EXPECT_NE(message({IkTarget{3, Vec3::Zero()}}, d).find("damping 0"), std::string::npos);
}
