// key_blend / interpolate_keys: the weights reproduce KeyframeTrack for every mode the filter uses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../common/error_messages.h"
#include "common/error.h"
#include "keyframe/key_blend.h"
#include "keyframe/tangents.h"
#include "keyframe/track.h"

using animkit::Extrapolation;
using animkit::Interpolation;
using animkit::KeyBlendOptions;
using animkit::TCB;
using animkit::test::message_of;

TEST(KeyframeKeyBlend, MatchesKeyframeTrackForEveryMode) {
  Eigen::VectorXd times(5);
  times << 0.0, 0.3, 1.0, 1.2, 2.5;
  Eigen::MatrixXd values(5, 7);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j) values(k, j) = std::sin(1.3 * k + 0.7 * j) + 0.1 * j;
  const Interpolation modes[] = {Interpolation::Constant, Interpolation::Linear,
                                 Interpolation::CatmullRom, Interpolation::KochanekBartels};
  const Extrapolation extrapolations[] = {Extrapolation::Constant, Extrapolation::Linear,
                                          Extrapolation::Cycle};
  Eigen::VectorXd out(7);
  for (auto mode : modes) {
    for (auto before : extrapolations) {
      for (auto after : extrapolations) {
        KeyBlendOptions options;
        options.mode = mode;
        options.tcb = TCB{0.2, -0.5, 0.4};
        options.before = before;
        options.after = after;
        animkit::KeyframeTrack track(times, values, mode);
        track.set_tcb(options.tcb);
        track.set_extrapolation(before, after);
        for (double t = -1.0; t <= 4.0; t += 0.0371) {
          animkit::interpolate_keys(times, values, options, t, out);
          const Eigen::VectorXd expected = track.evaluate(t);
          EXPECT_LT((out - expected).cwiseAbs().maxCoeff(), 1e-13)
              << animkit::to_string(mode) << " " << animkit::to_string(before) << " "
              << animkit::to_string(after) << " t=" << t;
        }
      }
    }
  }
}

TEST(KeyframeKeyBlend, WeightsAreAPartitionOfUnityInside) {
  Eigen::VectorXd times(4);
  times << 0.0, 1.0, 1.5, 4.0;
  KeyBlendOptions options;
  options.mode = Interpolation::CatmullRom;
  for (double t = 0.0; t <= 4.0; t += 0.1) {
    const animkit::KeyBlend blend = animkit::key_blend(times, options, t);
    double sum = 0.0;
    for (int j = 0; j < blend.count; ++j) sum += blend.weight[j];
    EXPECT_NEAR(sum, 1.0, 1e-15) << t;
    EXPECT_LE(blend.count, 4);
  }
  const animkit::KeyBlend at_key = animkit::key_blend(times, options, 1.5);
  for (int j = 0; j < at_key.count; ++j) {
    EXPECT_EQ(at_key.weight[j], at_key.index[j] == 2 ? 1.0 : 0.0);
  }
}

TEST(KeyframeKeyBlend, TangentStencils) {
  const double t[] = {0.0, 1.0, 3.0, 3.5};
  const auto cr = animkit::catmull_rom_tangent(t, 4, 2, false);
  ASSERT_EQ(cr.count, 2);
  EXPECT_EQ(cr.index[0], 1);
  EXPECT_EQ(cr.index[1], 3);
  EXPECT_DOUBLE_EQ(cr.weight[1], 1.0 / 2.5);
  EXPECT_DOUBLE_EQ(cr.weight[0], -1.0 / 2.5);
  const auto end = animkit::catmull_rom_tangent(t, 4, 3, false);
  EXPECT_DOUBLE_EQ(end.weight[1], 2.0);
  const auto seam = animkit::catmull_rom_tangent(t, 4, 0, true);
  EXPECT_EQ(seam.index[0], 2);
  EXPECT_EQ(seam.index[1], 1);
  EXPECT_DOUBLE_EQ(seam.weight[1], 1.0 / (1.0 - (3.0 - 3.5)));
}

TEST(KeyframeKeyBlend, BadInputIsNamed) {
  Eigen::VectorXd times(3);
  times << 0.0, 2.0, 1.0;
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(3, 2);
  Eigen::VectorXd out(2);
  KeyBlendOptions options;
  EXPECT_NE(message_of([&] { animkit::interpolate_keys(times, values, options, 0.5, out); })
                .find("key 2 at t = 1 is not after key 1 at t = 2"),
            std::string::npos);
  times << 0.0, 1.0, 2.0;
  options.mode = Interpolation::Hermite;
  EXPECT_NE(message_of([&] { animkit::key_blend(times, options, 0.5); }).find("Hermite"),
            std::string::npos);
  options.mode = Interpolation::Linear;
  EXPECT_NE(message_of([&] { animkit::key_blend(times, options, std::nan("")); }).find("NaN"),
            std::string::npos);
  Eigen::VectorXd wrong(3);
  EXPECT_NE(message_of([&] { animkit::interpolate_keys(times, values, options, 0.5, wrong); })
                .find("output has 3"),
            std::string::npos);
}

TEST(KeyframeKeyBlend, ApplyRoundsAndClampsIntegers) {
  animkit::KeyBlend blend;
  blend.count = 2;
  blend.index[0] = 0;
  blend.weight[0] = 0.75;
  blend.index[1] = 2;
  blend.weight[1] = 0.25;
  const short k0[4] = {0, 10, 32000, -32000};
  const short k1[4] = {99, 99, 99, 99};  // not in the blend
  const short k2[4] = {4, 13, 32767, -32768};
  const short* keys[3] = {k0, k1, k2};
  short out[4];
  animkit::apply_key_blend(blend, keys, 4, out);
  EXPECT_EQ(out[0], 1);   // 1.0
  EXPECT_EQ(out[1], 11);  // 10.75 rounds up
  EXPECT_EQ(out[2], 32192);
  EXPECT_EQ(out[3], -32192);
  // Out of range and NaN: clamped, NaN becomes 0.
  blend.weight[0] = 2.0;
  const double d0[3] = {1e6, -1e6, std::nan("")};
  const double d2[3] = {0.0, 0.0, 0.0};
  const double* dkeys[3] = {d0, nullptr, d2};
  short clamped[3];
  animkit::apply_key_blend(blend, dkeys, 3, clamped);
  EXPECT_EQ(clamped[0], 32767);
  EXPECT_EQ(clamped[1], -32768);
  EXPECT_EQ(clamped[2], 0);
  // Floating output: the plain weighted sum.
  const float f0[2] = {1.0f, 2.0f};
  const float f2[2] = {3.0f, -2.0f};
  const float* fkeys[3] = {f0, nullptr, f2};
  float fout[2];
  blend.weight[0] = 0.5;
  animkit::apply_key_blend(blend, fkeys, 2, fout);
  EXPECT_FLOAT_EQ(fout[0], 0.5f + 0.75f);
  EXPECT_FLOAT_EQ(fout[1], 1.0f - 0.5f);
}
