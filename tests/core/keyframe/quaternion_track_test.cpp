// QuaternionTrack, slerp and squad: unit length, exact ends, constant angular velocity, keys passed,
// hemisphere correction, extrapolation and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/error_messages.h"
#include "common/error.h"
#include "keyframe/quaternion_track.h"

using animkit::Extrapolation;
using animkit::Quat;
using animkit::QuaternionTrack;
using animkit::RotationInterpolation;
using animkit::Vec3;
using animkit::test::message_of;

namespace {

Quat axis_angle(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// Rotation angle between two unit quaternions (radians, in [0, pi]).
double angle_between(const Quat& a, const Quat& b) {
  return 2.0 * std::atan2((a.conjugate() * b).vec().norm(), std::abs((a.conjugate() * b).w()));
}

QuaternionTrack generic_track(RotationInterpolation mode) {
  QuaternionTrack track(mode);
  track.add_key(0.0, axis_angle(0.3, Vec3(1, 0, 0)));
  track.add_key(1.0, axis_angle(1.2, Vec3(0, 1, 1)));
  track.add_key(2.0, axis_angle(-0.8, Vec3(1, 1, 0)));
  track.add_key(3.0, axis_angle(2.5, Vec3(0.2, -1, 0.4)));
  track.add_key(4.0, axis_angle(0.1, Vec3(0, 0, 1)));
  return track;
}

}  // namespace

TEST(QuaternionTrack, ResultsStayUnit) {
  for (auto mode : {RotationInterpolation::Slerp, RotationInterpolation::Squad}) {
    QuaternionTrack track = generic_track(mode);
    track.set_extrapolation(Extrapolation::Linear, Extrapolation::Cycle);
    for (double t = -3.0; t <= 9.0; t += 0.0137) {
      EXPECT_NEAR(track.evaluate(t).norm(), 1.0, 1e-14) << t;
    }
  }
}

TEST(QuaternionTrack, SlerpIsExactAtTheEndsAndFollowsTheClosedForm) {
  const Quat q0 = axis_angle(0.4, Vec3(0, 0, 1));
  const Quat q1 = axis_angle(2.0, Vec3(0, 0, 1));
  const Quat a = animkit::slerp(q0, q1, 0.0);
  const Quat b = animkit::slerp(q0, q1, 1.0);
  EXPECT_EQ(a.coeffs(), q0.coeffs());
  EXPECT_EQ(b.coeffs(), q1.coeffs());
  for (double u = 0.0; u <= 1.0; u += 0.05) {
    const Quat expected = axis_angle(0.4 + 1.6 * u, Vec3(0, 0, 1));
    EXPECT_LT((animkit::slerp(q0, q1, u).coeffs() - expected.coeffs()).norm(), 1e-15) << u;
  }
  // The track returns its keys exactly at key times.
  const QuaternionTrack track = generic_track(RotationInterpolation::Slerp);
  for (int k = 0; k < track.key_count(); ++k) {
    EXPECT_EQ(track.evaluate(track.key_time(k)).coeffs(), track.key(k).coeffs()) << k;
  }
}

TEST(QuaternionTrack, SlerpHasConstantAngularVelocity) {
  const Quat q0 = axis_angle(0.7, Vec3(1, 2, 3));
  const Quat q1 = axis_angle(-1.1, Vec3(-2, 1, 0.5));
  const double total = angle_between(q0, q1);
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const double step = angle_between(animkit::slerp(q0, q1, double(i) / steps),
                                      animkit::slerp(q0, q1, double(i + 1) / steps));
    EXPECT_NEAR(step, total / steps, 1e-12) << i;
  }
  // Nearly equal keys: no division by a vanishing sine.
  const Quat n1 = axis_angle(0.7 + 1e-14, Vec3(1, 2, 3));
  EXPECT_NEAR(animkit::slerp(q0, n1, 0.5).norm(), 1.0, 1e-15);
  EXPECT_LT(angle_between(animkit::slerp(q0, n1, 0.5), q0), 1e-13);
}

TEST(QuaternionTrack, SquadPassesThroughKeysAndIsSmooth) {
  const QuaternionTrack track = generic_track(RotationInterpolation::Squad);
  for (int k = 0; k < track.key_count(); ++k) {
    EXPECT_LT(angle_between(track.evaluate(track.key_time(k)), track.key(k)), 1e-15) << k;
  }
  // C1 at inner keys (uniform spacing): the one-sided angular velocities agree.
  const double h = 1e-6;
  for (int k = 1; k < 4; ++k) {
    const Quat q = track.evaluate(k);
    const Vec3 left = 2.0 * animkit::quat_log(track.evaluate(k - h).conjugate() * q) / h;
    const Vec3 right = 2.0 * animkit::quat_log(q.conjugate() * track.evaluate(k + h)) / h;
    EXPECT_LT((left - right).norm(), 1e-4 * (1.0 + right.norm())) << k;
  }
  // Slerp, by contrast, has a kink there.
  const QuaternionTrack lin = generic_track(RotationInterpolation::Slerp);
  const Quat q = lin.evaluate(2.0);
  const Vec3 left = animkit::quat_log(lin.evaluate(2.0 - h).conjugate() * q) / h;
  const Vec3 right = animkit::quat_log(q.conjugate() * lin.evaluate(2.0 + h)) / h;
  EXPECT_GT((left - right).norm(), 0.1);
}

TEST(QuaternionTrack, SquadOfEvenlySpacedCoaxialKeysIsSlerp) {
  // Equal angle steps about one axis: the control points coincide with the keys.
  QuaternionTrack squad(RotationInterpolation::Squad);
  QuaternionTrack slerp(RotationInterpolation::Slerp);
  for (int k = 0; k < 5; ++k) {
    squad.add_key(0.5 * k, axis_angle(0.6 * k, Vec3(1, -1, 2)));
    slerp.add_key(0.5 * k, axis_angle(0.6 * k, Vec3(1, -1, 2)));
  }
  for (double t = 0.0; t <= 2.0; t += 0.01) {
    EXPECT_LT(angle_between(squad.evaluate(t), slerp.evaluate(t)), 1e-12) << t;
  }
}

TEST(QuaternionTrack, HemisphereCorrectionTakesTheShortArc) {
  QuaternionTrack track;
  const Quat a = axis_angle(0.2, Vec3(0, 0, 1));
  Quat b = axis_angle(0.6, Vec3(0, 0, 1));
  b.coeffs() = -b.coeffs();  // the same rotation, on the other hemisphere
  track.add_key(0.0, a);
  track.add_key(1.0, b);
  EXPECT_GE(track.key(0).dot(track.key(1)), 0.0);
  EXPECT_EQ(track.key(1).coeffs(), (-b.coeffs()).eval());
  // Midway is a rotation of 0.4 about z, not the long way round.
  EXPECT_LT(angle_between(track.evaluate(0.5), axis_angle(0.4, Vec3(0, 0, 1))), 1e-14);
  // Keys are normalized on input.
  QuaternionTrack scaled;
  scaled.add_key(0.0, Quat(2.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(scaled.key(0).w(), 1.0);
}

TEST(QuaternionTrack, Extrapolation) {
  QuaternionTrack track;
  const Vec3 z(0, 0, 1);
  track.add_key(1.0, axis_angle(0.0, z));
  track.add_key(2.0, axis_angle(0.3, z));
  track.add_key(3.0, axis_angle(0.5, z));
  EXPECT_LT(angle_between(track.evaluate(-4.0), track.key(0)), 1e-15);
  EXPECT_LT(angle_between(track.evaluate(7.0), track.key(2)), 1e-15);
  track.set_extrapolation(Extrapolation::Linear, Extrapolation::Linear);
  // Continue at the end segments' angular velocities: 0.3 rad/s before, 0.2 rad/s after.
  EXPECT_LT(angle_between(track.evaluate(0.0), axis_angle(-0.3, z)), 1e-14);
  EXPECT_LT(angle_between(track.evaluate(4.5), axis_angle(0.8, z)), 1e-14);
  track.set_extrapolation(Extrapolation::Cycle, Extrapolation::Cycle);
  for (double t = 1.0; t < 3.0; t += 0.1) {
    EXPECT_LT(angle_between(track.evaluate(t + 4.0), track.evaluate(t)), 1e-12) << t;
    EXPECT_LT(angle_between(track.evaluate(t - 2.0), track.evaluate(t)), 1e-12) << t;
  }
  track.set_interpolation(RotationInterpolation::Constant);
  EXPECT_EQ(track.evaluate(2.99).coeffs(), track.key(1).coeffs());
}

TEST(QuaternionTrack, BatchMatchesSingle) {
  const QuaternionTrack track = generic_track(RotationInterpolation::Squad);
  Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(1000, -1.0, 5.0);
  Eigen::MatrixXd out(1000, 4);
  track.evaluate_batch(times, out);
  for (int i = 0; i < 1000; i += 37) {
    const Quat q = track.evaluate(times[i]);
    EXPECT_EQ(out(i, 0), q.w());
    EXPECT_EQ(out(i, 3), q.z());
  }
}

TEST(QuaternionTrack, BadInputIsNamed) {
  QuaternionTrack track;
  track.add_key(0.0, Quat::Identity());
  EXPECT_NE(message_of([&] { track.add_key(1.0, Quat(0, 0, 0, 0)); }).find("key 1 quaternion"),
            std::string::npos);
  EXPECT_NE(message_of([&] { track.add_key(1.0, Quat(std::nan(""), 0, 0, 1)); }).find("norm"),
            std::string::npos);
  EXPECT_NE(message_of([&] { track.add_key(0.0, Quat::Identity()); }).find("key 1 at t = 0 is not after key 0"),
            std::string::npos);
  Eigen::MatrixXd q(2, 3);
  q.setZero();
  EXPECT_NE(message_of([&] { QuaternionTrack(Eigen::Vector2d(0, 1), q); }).find("3 columns"),
            std::string::npos);
  EXPECT_NE(message_of([] { QuaternionTrack().evaluate(0.0); }).find("no keys"), std::string::npos);
}
