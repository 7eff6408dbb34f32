#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "common/cpu_features.h"
#include "common/error.h"

namespace {

using animkit::CpuFeature;
using animkit::SimdSetting;

constexpr CpuFeature kFeatures[] = {CpuFeature::Avx2, CpuFeature::Fma, CpuFeature::Avx512f,
                                    CpuFeature::Avx512vl};

// The Error message parse_simd_setting throws for `value` ("" when it does not throw).
std::string parse_error(const char* value) {
  try {
    animkit::parse_simd_setting(value);
  } catch (const animkit::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CpuFeatures, ParsesTheAcceptedValues) {
  EXPECT_EQ(animkit::parse_simd_setting(nullptr), SimdSetting::Native);
  EXPECT_EQ(animkit::parse_simd_setting(""), SimdSetting::Native);
  EXPECT_EQ(animkit::parse_simd_setting("native"), SimdSetting::Native);
  EXPECT_EQ(animkit::parse_simd_setting("avx2"), SimdSetting::Avx2);
  EXPECT_EQ(animkit::parse_simd_setting("none"), SimdSetting::None);
  for (const SimdSetting s : {SimdSetting::Native, SimdSetting::Avx2, SimdSetting::None}) {
    EXPECT_EQ(animkit::parse_simd_setting(animkit::simd_setting_name(s)), s) << animkit::simd_setting_name(s);
  }
}

TEST(CpuFeatures, RejectsOtherValuesNamingVariableValueAndChoices) {
  for (const char* bad : {"AVX2", "Native", "avx512", "sse2", "scalar", " none", "none ", "avx2,fma", "0"}) {
    const std::string message = parse_error(bad);
    ASSERT_FALSE(message.empty()) << "'" << bad << "' was accepted";
    EXPECT_NE(message.find("ANIMKIT_SIMD"), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("\"") + bad + "\""), std::string::npos) << message;
    for (const char* choice : {"\"native\"", "\"avx2\"", "\"none\""}) {
      EXPECT_NE(message.find(choice), std::string::npos) << message;
    }
  }
}

TEST(CpuFeatures, SettingsAllowNestedFeatureSets) {
  for (const CpuFeature f : kFeatures) {
    EXPECT_TRUE(animkit::simd_setting_allows(SimdSetting::Native, f)) << static_cast<int>(f);
    EXPECT_FALSE(animkit::simd_setting_allows(SimdSetting::None, f)) << static_cast<int>(f);
  }
  EXPECT_TRUE(animkit::simd_setting_allows(SimdSetting::Avx2, CpuFeature::Avx2));
  EXPECT_TRUE(animkit::simd_setting_allows(SimdSetting::Avx2, CpuFeature::Fma));
  EXPECT_FALSE(animkit::simd_setting_allows(SimdSetting::Avx2, CpuFeature::Avx512f));
  EXPECT_FALSE(animkit::simd_setting_allows(SimdSetting::Avx2, CpuFeature::Avx512vl));
}

TEST(CpuFeatures, AnInvalidEnvironmentValueFallsBackToNativeWithAMessage) {
  std::string warning = "stale";
  EXPECT_EQ(animkit::detail::simd_setting_from_environment("none", warning), SimdSetting::None);
  EXPECT_TRUE(warning.empty()) << warning;
  EXPECT_EQ(animkit::detail::simd_setting_from_environment(nullptr, warning), SimdSetting::Native);
  EXPECT_TRUE(warning.empty()) << warning;
  EXPECT_EQ(animkit::detail::simd_setting_from_environment("avx-512", warning), SimdSetting::Native);
  EXPECT_NE(warning.find("ANIMKIT_SIMD=\"avx-512\""), std::string::npos) << warning;
  EXPECT_NE(warning.find("using \"native\""), std::string::npos) << warning;
}

// The setting in force is the one this process's ANIMKIT_SIMD names (the core test binary runs
// under unset, "avx2" and "none"), and cpu_allows is what the CPU has, cut down by that setting:
// nothing at all under "none", no AVX-512 under "avx2".
TEST(CpuFeatures, CpuAllowsCombinesTheCpuAndTheEnvironment) {
  std::string warning;
  const SimdSetting expected = animkit::detail::simd_setting_from_environment(std::getenv("ANIMKIT_SIMD"), warning);
  EXPECT_EQ(animkit::simd_setting(), expected);
  for (const CpuFeature f : kFeatures) {
    const bool allowed = animkit::cpu_allows(f);
    EXPECT_EQ(allowed, animkit::cpu_supports(f) && animkit::simd_setting_allows(expected, f)) << static_cast<int>(f);
    if (expected == SimdSetting::None) {
      EXPECT_FALSE(allowed) << static_cast<int>(f);
    }
    if (expected == SimdSetting::Avx2 && (f == CpuFeature::Avx512f || f == CpuFeature::Avx512vl)) {
      EXPECT_FALSE(allowed) << static_cast<int>(f);
    }
    if (expected == SimdSetting::Native) {
      EXPECT_EQ(allowed, animkit::cpu_supports(f)) << static_cast<int>(f);
    }
    EXPECT_EQ(animkit::cpu_allows(f), allowed) << "a second answer differs, feature " << static_cast<int>(f);
  }
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  EXPECT_EQ(animkit::cpu_supports(CpuFeature::Avx2), static_cast<bool>(__builtin_cpu_supports("avx2")));
  EXPECT_EQ(animkit::cpu_supports(CpuFeature::Fma), static_cast<bool>(__builtin_cpu_supports("fma")));
  EXPECT_EQ(animkit::cpu_supports(CpuFeature::Avx512f), static_cast<bool>(__builtin_cpu_supports("avx512f")));
  EXPECT_EQ(animkit::cpu_supports(CpuFeature::Avx512vl), static_cast<bool>(__builtin_cpu_supports("avx512vl")));
#endif
}
