// KeyframeTrack: closed-form checks of every interpolation mode, extrapolation, cycles and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../common/error_messages.h"
#include "common/error.h"
#include "keyframe/hermite.h"
#include "keyframe/track.h"

using animkit::Extrapolation;
using animkit::Interpolation;
using animkit::KeyframeTrack;
using animkit::TCB;
using animkit::test::expect_error;

namespace {

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// One-sided finite differences of a scalar track at t: left (from below) and right (from above).
double left_slope(const KeyframeTrack& track, double t, double h = 1e-7) {
  return (track.evaluate_scalar(t) - track.evaluate_scalar(t - h)) / h;
}
double right_slope(const KeyframeTrack& track, double t, double h = 1e-7) {
  return (track.evaluate_scalar(t + h) - track.evaluate_scalar(t)) / h;
}

KeyframeTrack scalar_track(const Eigen::VectorXd& t, const Eigen::VectorXd& p, Interpolation mode) {
  return KeyframeTrack(t, p, mode);
}

}  // namespace

TEST(KeyframeTrack, LinearMidpointAndExactKeys) {
  KeyframeTrack track(2, Interpolation::Linear);
  track.add_key(0.0, vec({0.0, 10.0}));
  track.add_key(2.0, vec({4.0, -2.0}));
  track.add_key(3.0, vec({5.0, 0.0}));
  const Eigen::VectorXd mid = track.evaluate(1.0);
  EXPECT_DOUBLE_EQ(mid[0], 2.0);
  EXPECT_DOUBLE_EQ(mid[1], 4.0);
  const Eigen::VectorXd q = track.evaluate(0.5);
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(q[1], 7.0);
  EXPECT_DOUBLE_EQ(track.evaluate(2.5)[0], 4.5);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(track.evaluate(track.key_time(k)), track.key_value(k)) << "key " << k;
  }
}

TEST(KeyframeTrack, StepHoldsUntilTheNextKey) {
  const KeyframeTrack track = scalar_track(vec({0.0, 1.0, 2.5}), vec({3.0, -1.0, 7.0}),
                                           Interpolation::Constant);
  EXPECT_EQ(track.evaluate_scalar(0.0), 3.0);
  EXPECT_EQ(track.evaluate_scalar(0.999999), 3.0);
  EXPECT_EQ(track.evaluate_scalar(1.0), -1.0);
  EXPECT_EQ(track.evaluate_scalar(2.4), -1.0);
  EXPECT_EQ(track.evaluate_scalar(2.5), 7.0);
}

TEST(KeyframeTrack, HermiteBasisValues) {
  const auto b = animkit::hermite_basis(0.5);
  EXPECT_DOUBLE_EQ(b.h00, 0.5);
  EXPECT_DOUBLE_EQ(b.h10, 0.125);
  EXPECT_DOUBLE_EQ(b.h01, 0.5);
  EXPECT_DOUBLE_EQ(b.h11, -0.125);
  const auto q = animkit::hermite_basis(0.25);
  EXPECT_DOUBLE_EQ(q.h00, 0.84375);
  EXPECT_DOUBLE_EQ(q.h10, 0.140625);
  EXPECT_DOUBLE_EQ(q.h01, 0.15625);
  EXPECT_DOUBLE_EQ(q.h11, -0.046875);
  const auto e0 = animkit::hermite_basis(0.0);
  const auto e1 = animkit::hermite_basis(1.0);
  EXPECT_EQ(e0.h00, 1.0);
  EXPECT_EQ(e0.h10, 0.0);
  EXPECT_EQ(e1.h01, 1.0);
  EXPECT_EQ(e1.h11, 0.0);
}

TEST(KeyframeTrack, HermiteReproducesACubicWithItsDerivatives) {
  // Cubic Hermite interpolation is exact for cubics when the tangents are the true derivatives.
  auto f = [](double t) { return 0.3 * t * t * t - 1.2 * t * t + 0.5 * t + 2.0; };
  auto df = [](double t) { return 0.9 * t * t - 2.4 * t + 0.5; };
  const Eigen::VectorXd times = vec({-1.0, 0.2, 1.5, 4.0});
  KeyframeTrack track(1, Interpolation::Hermite);
  for (int k = 0; k < times.size(); ++k) {
    track.add_key(times[k], f(times[k]));
    track.set_tangent(k, vec({df(times[k])}));
  }
  for (double t = -1.0; t <= 4.0; t += 0.037) EXPECT_NEAR(track.evaluate_scalar(t), f(t), 1e-12) << t;
}

TEST(KeyframeTrack, HermiteUsesOutTangentThenInTangent) {
  KeyframeTrack track(1, Interpolation::Hermite);
  track.add_key(0.0, 1.0);
  track.add_key(2.0, 3.0);
  track.set_tangents(0, vec({100.0}), vec({0.5}));
  track.set_tangents(1, vec({-1.5}), vec({100.0}));
  // p(s) = h00 p0 + h10 h m0 + h01 p1 + h11 h m1 at s = 0.25, h = 2.
  const double expected = 0.84375 * 1.0 + 0.140625 * 2.0 * 0.5 + 0.15625 * 3.0 - 0.046875 * 2.0 * -1.5;
  EXPECT_NEAR(track.evaluate_scalar(0.5), expected, 1e-15);
}

TEST(KeyframeTrack, CatmullRomTangentsAtNonUniformTimes) {
  const Eigen::VectorXd t = vec({0.0, 1.0, 3.0, 3.5});
  const Eigen::VectorXd p = vec({0.0, 2.0, 1.0, 4.0});
  const KeyframeTrack track = scalar_track(t, p, Interpolation::CatmullRom);
  // Inner keys: m_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1}); the track is C1 there.
  EXPECT_NEAR(left_slope(track, 1.0), (1.0 - 0.0) / 3.0, 1e-5);
  EXPECT_NEAR(right_slope(track, 1.0), (1.0 - 0.0) / 3.0, 1e-5);
  EXPECT_NEAR(left_slope(track, 3.0), (4.0 - 2.0) / 2.5, 1e-5);
  EXPECT_NEAR(right_slope(track, 3.0), (4.0 - 2.0) / 2.5, 1e-5);
  // Ends: one-sided differences.
  EXPECT_NEAR(right_slope(track, 0.0), 2.0, 1e-5);
  EXPECT_NEAR(left_slope(track, 3.5), (4.0 - 1.0) / 0.5, 1e-5);
  // Midpoint of segment [1, 3]: h = 2, m1 = 1/3, m2 = 0.8.
  const double mid = 0.5 * 2.0 + 0.125 * 2.0 * (1.0 / 3.0) + 0.5 * 1.0 - 0.125 * 2.0 * 0.8;
  EXPECT_NEAR(track.evaluate_scalar(2.0), mid, 1e-15);
}

TEST(KeyframeTrack, CatmullRomIsExactForQuadraticsOnUniformTimes) {
  // Central differences are exact for quadratics, and Hermite is exact given exact tangents.
  auto f = [](double t) { return 1.5 * t * t - 2.0 * t + 0.25; };
  Eigen::VectorXd t(6), p(6);
  for (int k = 0; k < 6; ++k) {
    t[k] = 0.5 + 0.4 * k;
    p[k] = f(t[k]);
  }
  const KeyframeTrack track = scalar_track(t, p, Interpolation::CatmullRom);
  for (double x = t[1]; x <= t[4]; x += 0.01) EXPECT_NEAR(track.evaluate_scalar(x), f(x), 1e-13) << x;
  // And exact for linear functions at any spacing.
  const Eigen::VectorXd tn = vec({0.0, 0.1, 0.7, 2.0, 2.2});
  const KeyframeTrack line = scalar_track(tn, 3.0 * tn.array() - 1.0, Interpolation::CatmullRom);
  for (double x = 0.0; x <= 2.2; x += 0.013) EXPECT_NEAR(line.evaluate_scalar(x), 3.0 * x - 1.0, 1e-13);
}

TEST(KeyframeTrack, BezierWithThirdHandlesIsHermite) {
  // Handles at a third of each segment in time: x(u) is linear in u and the value cubic is the
  // Hermite cubic with tangent m = 3 (handle - key) / dt.
  const Eigen::VectorXd t = vec({0.0, 0.6, 2.0, 2.5});
  const Eigen::VectorXd p = vec({1.0, -1.0, 0.5, 2.0});
  const Eigen::VectorXd m = vec({2.0, 0.0, -3.0, 1.0});
  KeyframeTrack bezier(1, Interpolation::Bezier);
  KeyframeTrack hermite(1, Interpolation::Hermite);
  for (int k = 0; k < 4; ++k) {
    bezier.add_key(t[k], p[k]);
    hermite.add_key(t[k], p[k]);
    hermite.set_tangent(k, vec({m[k]}));
  }
  for (int k = 0; k < 4; ++k) {
    const double hl = k > 0 ? (t[k] - t[k - 1]) / 3.0 : 0.1;
    const double hr = k < 3 ? (t[k + 1] - t[k]) / 3.0 : 0.1;
    bezier.set_handles(k, t[k] - hl, vec({p[k] - m[k] * hl}), t[k] + hr, vec({p[k] + m[k] * hr}));
  }
  for (double x = 0.0; x <= 2.5; x += 0.0123) {
    EXPECT_NEAR(bezier.evaluate_scalar(x), hermite.evaluate_scalar(x), 1e-13) << x;
  }
}

TEST(KeyframeTrack, BezierSolvesTheTimeCubic) {
  // Generic handles: points (x(u), y(u)) of the Bezier curve must lie on the track.
  KeyframeTrack track(2, Interpolation::Bezier);
  track.add_key(1.0, vec({0.0, 1.0}));
  track.add_key(3.0, vec({2.0, -1.0}));
  track.set_handles(0, 0.5, vec({0.0, 0.0}), 2.6, vec({5.0, 3.0}));
  track.set_handles(1, 2.9, vec({-4.0, 0.0}), 4.0, vec({0.0, 0.0}));
  const double x[4] = {1.0, 2.6, 2.9, 3.0};
  const double y0[4] = {0.0, 5.0, -4.0, 2.0};
  const double y1[4] = {1.0, 3.0, 0.0, -1.0};
  auto bez = [](const double* b, double u) {
    const double v = 1.0 - u;
    return v * v * v * b[0] + 3 * u * v * v * b[1] + 3 * u * u * v * b[2] + u * u * u * b[3];
  };
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const Eigen::VectorXd val = track.evaluate(bez(x, u));
    EXPECT_NEAR(val[0], bez(y0, u), 1e-10) << u;
    EXPECT_NEAR(val[1], bez(y1, u), 1e-10) << u;
  }
}

TEST(KeyframeTrack, BezierShortensOverlongHandlesLikeBlender) {
  // len0 + len1 = 1.5 + 1.5 > h = 2: both scaled by 2 / 3 (time and value offsets).
  KeyframeTrack track(1, Interpolation::Bezier);
  track.add_key(0.0, 0.0);
  track.add_key(2.0, 1.0);
  track.set_handles(0, -1.0, vec({0.0}), 1.5, vec({3.0}));
  track.set_handles(1, 0.5, vec({-2.0}), 3.0, vec({1.0}));
  const double f = 2.0 / 3.0;
  const double x[4] = {0.0, f * 1.5, 2.0 - f * 1.5, 2.0};
  const double y[4] = {0.0, f * 3.0, 1.0 + f * (-3.0), 1.0};
  auto bez = [](const double* b, double u) {
    const double v = 1.0 - u;
    return v * v * v * b[0] + 3 * u * v * v * b[1] + 3 * u * u * v * b[2] + u * u * u * b[3];
  };
  double previous = -1.0;
  for (double u = 0.0; u <= 1.0; u += 0.02) {
    const double xu = bez(x, u);
    EXPECT_GE(xu, previous);  // the shortened time cubic is monotone
    previous = xu;
    EXPECT_NEAR(track.evaluate_scalar(xu), bez(y, u), 1e-10) << u;
  }
}

TEST(KeyframeTrack, KochanekBartelsWithZeroTcbIsCatmullRom) {
  const Eigen::VectorXd uniform = vec({0.0, 0.5, 1.0, 1.5, 2.0});
  const Eigen::VectorXd uneven = vec({0.0, 0.2, 1.0, 1.3, 3.0});
  const Eigen::VectorXd p = vec({0.0, 1.0, -0.5, 2.0, 1.0});
  for (const Eigen::VectorXd& t : {uniform, uneven}) {
    const KeyframeTrack kb = scalar_track(t, p, Interpolation::KochanekBartels);
    const KeyframeTrack cr = scalar_track(t, p, Interpolation::CatmullRom);
    for (double x = t[0]; x <= t[4]; x += 0.01) {
      EXPECT_NEAR(kb.evaluate_scalar(x), cr.evaluate_scalar(x), 1e-14) << x;
    }
  }
}

TEST(KeyframeTrack, KochanekBartelsLimits) {
  const Eigen::VectorXd t = vec({0.0, 1.0, 2.0, 3.0, 4.0});
  const Eigen::VectorXd p = vec({0.0, 2.0, 1.0, 3.0, -1.0});
  // Continuity -1 on uniform keys: both tangents of a segment equal its chord slope, a straight line.
  KeyframeTrack box = scalar_track(t, p, Interpolation::KochanekBartels);
  box.set_tcb(TCB{0.0, -1.0, 0.0});
  const KeyframeTrack linear = scalar_track(t, p, Interpolation::Linear);
  // Tension 1: zero tangents, Hermite with m = 0.
  KeyframeTrack tight = scalar_track(t, p, Interpolation::KochanekBartels);
  tight.set_tcb(TCB{1.0, 0.0, 0.0});
  const KeyframeTrack flat = scalar_track(t, p, Interpolation::Hermite);
  for (double x = 0.0; x <= 4.0; x += 0.01) {
    EXPECT_NEAR(box.evaluate_scalar(x), linear.evaluate_scalar(x), 1e-14) << x;
    EXPECT_NEAR(tight.evaluate_scalar(x), flat.evaluate_scalar(x), 1e-14) << x;
  }
  // Bias +1: the outgoing slope at an inner key is the chord before it, d- / h on uniform keys.
  KeyframeTrack post = scalar_track(t, p, Interpolation::KochanekBartels);
  post.set_tcb(TCB{0.0, 0.0, 1.0});
  EXPECT_NEAR((post.evaluate_scalar(2.0 + 1e-7) - post.evaluate_scalar(2.0)) / 1e-7, 1.0 - 2.0, 1e-5);
}

TEST(KeyframeTrack, KochanekBartelsNonUniformTimeCorrection) {
  // Inner key 1 with h- = 0.5, h+ = 2, T = 0.2, C = 0.3, B = -0.4: outgoing slope
  //   2/(h- + h+) [(1-T)(1+C)(1+B)/2 d- + (1-T)(1-C)(1-B)/2 d+].
  const Eigen::VectorXd t = vec({0.0, 0.5, 2.5});
  const Eigen::VectorXd p = vec({1.0, 2.0, 0.0});
  KeyframeTrack track = scalar_track(t, p, Interpolation::KochanekBartels);
  const TCB tcb{0.2, 0.3, -0.4};
  track.set_tcb(1, tcb);
  const double dm = 1.0, dp = -2.0;
  const double out = 2.0 / 2.5 * (0.8 * 1.3 * 0.6 / 2 * dm + 0.8 * 0.7 * 1.4 / 2 * dp);
  const double in = 2.0 / 2.5 * (0.8 * 0.7 * 0.6 / 2 * dm + 0.8 * 1.3 * 1.4 / 2 * dp);
  const double h = 1e-7;
  EXPECT_NEAR((track.evaluate_scalar(0.5 + h) - track.evaluate_scalar(0.5)) / h, out, 1e-5);
  EXPECT_NEAR((track.evaluate_scalar(0.5) - track.evaluate_scalar(0.5 - h)) / h, in, 1e-5);
}

TEST(KeyframeTrack, PerSegmentModes) {
  KeyframeTrack track = scalar_track(vec({0.0, 1.0, 2.0, 3.0}), vec({0.0, 1.0, 3.0, 2.0}),
                                     Interpolation::Linear);
  track.set_interpolation(0, Interpolation::Constant);
  track.set_interpolation(2, Interpolation::CatmullRom);
  EXPECT_EQ(track.interpolation(1), Interpolation::Linear);
  EXPECT_EQ(track.evaluate_scalar(0.7), 0.0);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(1.5), 2.0);
  // CR on [2, 3]: m2 = (2 - 1) / 2, m3 = (2 - 3) / 1.
  EXPECT_NEAR(track.evaluate_scalar(2.5), 0.5 * 3 + 0.125 * 0.5 + 0.5 * 2 - 0.125 * -1.0, 1e-15);
}

TEST(KeyframeTrack, Extrapolation) {
  const Eigen::VectorXd t = vec({1.0, 2.0, 4.0});
  const Eigen::VectorXd p = vec({1.0, 3.0, 2.0});
  KeyframeTrack track = scalar_track(t, p, Interpolation::Linear);
  EXPECT_EQ(track.evaluate_scalar(-5.0), 1.0);
  EXPECT_EQ(track.evaluate_scalar(10.0), 2.0);
  track.set_extrapolation(Extrapolation::Linear, Extrapolation::Linear);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(0.0), 1.0 - 2.0);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(6.0), 2.0 - 1.0);
  // Catmull-Rom: the one-sided end slopes.
  track.set_interpolation(Interpolation::CatmullRom);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(0.5), 1.0 - 0.5 * 2.0);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(5.0), 2.0 + 1.0 * -0.5);
  // Hermite: the out tangent of the first key, the in tangent of the last.
  track.set_interpolation(Interpolation::Hermite);
  track.set_tangents(0, vec({9.0}), vec({0.25}));
  track.set_tangents(2, vec({-4.0}), vec({9.0}));
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(-1.0), 1.0 - 2.0 * 0.25);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(4.5), 2.0 - 0.5 * 4.0);
  // Step segments extrapolate flat.
  track.set_interpolation(Interpolation::Constant);
  EXPECT_EQ(track.evaluate_scalar(-1.0), 1.0);
  // Bezier: the handle direction.
  track.set_interpolation(Interpolation::Bezier);
  track.set_handles(0, 0.5, vec({0.0}), 1.5, vec({2.0}));
  track.set_handles(2, 3.0, vec({4.0}), 5.0, vec({0.0}));
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(0.0), 1.0 - 1.0 * 2.0);
  EXPECT_DOUBLE_EQ(track.evaluate_scalar(5.0), 2.0 + 1.0 * -2.0);
  // Linear extrapolation continues the curve with matching slope (finite difference at the end).
  track.set_interpolation(Interpolation::KochanekBartels);
  track.set_tcb(TCB{0.3, -0.2, 0.5});
  const double h = 1e-6;
  const double inside = (track.evaluate_scalar(4.0) - track.evaluate_scalar(4.0 - h)) / h;
  const double outside = (track.evaluate_scalar(4.0 + h) - track.evaluate_scalar(4.0)) / h;
  EXPECT_NEAR(inside, outside, 1e-5);
}

TEST(KeyframeTrack, CycleRepeatsAndIsContinuous) {
  // A closed loop (first value = last value), Catmull-Rom, cycling both ways: periodic and C1 at the
  // seam, because the end tangents use the neighbours across it.
  const Eigen::VectorXd t = vec({0.0, 0.7, 1.5, 2.0});
  const Eigen::VectorXd p = vec({1.0, 3.0, -1.0, 1.0});
  KeyframeTrack track = scalar_track(t, p, Interpolation::CatmullRom);
  track.set_extrapolation(Extrapolation::Cycle, Extrapolation::Cycle);
  for (double x = 0.0; x < 2.0; x += 0.031) {
    EXPECT_NEAR(track.evaluate_scalar(x + 2.0), track.evaluate_scalar(x), 1e-12) << x;
    EXPECT_NEAR(track.evaluate_scalar(x - 6.0), track.evaluate_scalar(x), 1e-12) << x;
  }
  const double h = 1e-6;
  EXPECT_NEAR(track.evaluate_scalar(2.0 - h), track.evaluate_scalar(2.0 + h), 1e-5);
  const double left = (track.evaluate_scalar(2.0) - track.evaluate_scalar(2.0 - h)) / h;
  const double right = (track.evaluate_scalar(2.0 + h) - track.evaluate_scalar(2.0)) / h;
  // Seam slope: (p_1 - p_{n-2}) / (t_1 + T - t_{n-2}) = (3 - -1) / (0.7 + 2 - 1.5).
  EXPECT_NEAR(left, 4.0 / 1.2, 1e-4);
  EXPECT_NEAR(right, 4.0 / 1.2, 1e-4);
  // Without cycling on both sides the end tangent is one-sided, so the seam has a kink.
  track.set_extrapolation(Extrapolation::Constant, Extrapolation::Cycle);
  const double left1 = (track.evaluate_scalar(2.0) - track.evaluate_scalar(2.0 - h)) / h;
  EXPECT_NEAR(left1, (1.0 - -1.0) / 0.5, 1e-4);
}

TEST(KeyframeTrack, BatchMatchesSingleEvaluationInAnyOrder) {
  KeyframeTrack track(3, Interpolation::KochanekBartels);
  for (int k = 0; k < 20; ++k) {
    track.add_key(0.1 * k * k, vec({std::sin(k), std::cos(0.5 * k), 0.1 * k}));
  }
  track.set_interpolation(3, Interpolation::Bezier);
  track.set_interpolation(7, Interpolation::Constant);
  track.set_extrapolation(Extrapolation::Linear, Extrapolation::Cycle);
  const int count = 50000;
  Eigen::VectorXd times(count);
  for (int i = 0; i < count; ++i) times[i] = -5.0 + 50.0 * std::fmod(0.618034 * i, 1.0);
  Eigen::MatrixXd out(count, 3);
  track.evaluate_batch(times, out);
  const KeyframeTrack fresh = track;
  for (int i = 0; i < count; i += 97) {
    const Eigen::VectorXd v = fresh.evaluate(times[i]);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(out(i, d), v[d]) << i;
  }
  // A sorted sweep (the fast path) agrees with random access.
  std::sort(times.data(), times.data() + count);
  track.evaluate_batch(times, out);
  for (int i = 0; i < count; i += 101) EXPECT_EQ(out(i, 1), fresh.evaluate(times[i])[1]);
  // Tuple-major output (as VTK stores arrays): a strided view.
  std::vector<double> tuples(3 * 100);
  using Strides = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::Map<Eigen::MatrixXd, 0, Strides> view(tuples.data(), 100, 3, Strides(1, 3));
  track.evaluate_batch(times.head(100), view);
  for (int i = 0; i < 100; ++i) {
    for (int d = 0; d < 3; ++d) EXPECT_EQ(tuples[3 * i + d], fresh.evaluate(times[i])[d]) << i;
  }
}

TEST(KeyframeTrack, BatchWithClusteredKeysAndCycles) {
  // Most keys crowded at the start, a few far apart: the batch's segment grid has cells holding many
  // segments and cells holding none.
  KeyframeTrack track(1, Interpolation::CatmullRom);
  for (int k = 0; k < 30; ++k) track.add_key(1e-3 * k, std::sin(0.7 * k));
  track.add_key(5.0, 2.0);
  track.add_key(5.5, -1.0);
  track.add_key(9.0, 0.5);
  track.set_interpolation(31, Interpolation::Hermite);
  track.set_tangent(32, vec({3.0}));
  track.set_extrapolation(Extrapolation::Cycle, Extrapolation::Cycle);
  const int count = 20000;
  Eigen::VectorXd times(count);
  for (int i = 0; i < count; ++i) {
    const double u = std::fmod(0.754877666 * i, 1.0);
    times[i] = i % 3 == 0 ? 0.03 * u : -20.0 + 40.0 * u;
  }
  times[17] = 9.0;
  times[18] = 0.0;
  times[19] = 18.0;
  Eigen::MatrixXd out(count, 1);
  track.evaluate_batch(times, out);
  const KeyframeTrack fresh = track;
  for (int i = 0; i < count; ++i) EXPECT_EQ(out(i, 0), fresh.evaluate_scalar(times[i])) << i;
  EXPECT_EQ(out(17, 0), 0.5);
  EXPECT_EQ(out(18, 0), std::sin(0.0));
}

TEST(KeyframeTrack, NanTimeGivesNanAndSingleKeyIsConstant) {
  KeyframeTrack track(1);
  track.add_key(2.0, 5.0);
  track.set_extrapolation(Extrapolation::Linear, Extrapolation::Cycle);
  EXPECT_EQ(track.evaluate_scalar(-3.0), 5.0);
  EXPECT_EQ(track.evaluate_scalar(9.0), 5.0);
  EXPECT_TRUE(std::isnan(track.evaluate_scalar(std::numeric_limits<double>::quiet_NaN())));
}

TEST(KeyframeTrack, BadInputIsNamed) {
  expect_error([] { KeyframeTrack(vec({0.0, 1.0, 1.0}), vec({0.0, 1.0, 2.0})); },
               {"strictly increasing", "key 2", "t = 1", "key 1"});
  expect_error([] { KeyframeTrack(vec({0.0, 2.0, 1.0}), vec({0.0, 1.0, 2.0})); },
               {"key 2 at t = 1", "key 1 at t = 2"});
  expect_error([] { KeyframeTrack(vec({0.0, std::nan(""), 1.0}), vec({0.0, 1.0, 2.0})); },
               {"key 1", "not finite"});
  expect_error([] { KeyframeTrack(vec({0.0, 1.0}), vec({0.0, 1.0, 2.0})); },
               {"2 key times", "3 rows"});
  KeyframeTrack track(2);
  track.add_key(0.0, vec({1.0, 2.0}));
  expect_error([&] { track.add_key(-1.0, vec({1.0, 2.0})); }, {"key 1 at t = -1", "key 0 at t = 0"});
  expect_error([&] { track.add_key(1.0, vec({1.0})); }, {"1 components", "dimension 2"});
  expect_error([&] { track.add_key(1.0, vec({1.0, std::nan("")})); }, {"value[1]", "not finite"});
  expect_error([&] { track.add_key(std::nan(""), vec({1.0, 2.0})); }, {"key 1", "not finite"});
  expect_error([&] { track.set_tcb(0, TCB{1.5, 0.0, 0.0}); }, {"key 0", "tension = 1.5"});
  expect_error([&] { track.set_tcb(0, TCB{0.0, 0.0, -2.0}); }, {"bias = -2"});
  expect_error([&] { track.set_interpolation(3, Interpolation::Linear); }, {"key index 3"});
  expect_error([&] { track.set_handles(0, 0.5, vec({0.0, 0.0}), 1.0, vec({0.0, 0.0})); },
               {"key 0", "left handle time 0.5"});
  expect_error([] { KeyframeTrack(0); }, {"dimension = 0"});
  expect_error([] { KeyframeTrack(1).evaluate_scalar(0.0); }, {"no keys"});
}
