#include "common/cpu_features.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "common/error.h"

namespace animkit {

SimdSetting parse_simd_setting(const char* value) {
  if (value == nullptr || value[0] == '\0' || std::strcmp(value, "native") == 0) return SimdSetting::Native;
  if (std::strcmp(value, "avx2") == 0) return SimdSetting::Avx2;
  if (std::strcmp(value, "none") == 0) return SimdSetting::None;
  fail("ANIMKIT_SIMD=\"", value, "\" is not a valid setting: expected \"native\" (or unset), \"avx2\" or \"none\"");
}

const char* simd_setting_name(SimdSetting setting) {
  switch (setting) {
    case SimdSetting::Native: return "native";
    case SimdSetting::Avx2: return "avx2";
    case SimdSetting::None: return "none";
  }
  return "native";
}

bool simd_setting_allows(SimdSetting setting, CpuFeature feature) {
  switch (setting) {
    case SimdSetting::Native: return true;
    case SimdSetting::Avx2: return feature == CpuFeature::Avx2 || feature == CpuFeature::Fma;
    case SimdSetting::None: return false;
  }
  return false;
}

bool cpu_supports(CpuFeature feature) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  // Needed where this runs before the constructors of libgcc (a static initializer elsewhere).
  __builtin_cpu_init();
  switch (feature) {
    case CpuFeature::Avx2: return __builtin_cpu_supports("avx2");
    case CpuFeature::Fma: return __builtin_cpu_supports("fma");
    case CpuFeature::Avx512f: return __builtin_cpu_supports("avx512f");
    case CpuFeature::Avx512vl: return __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  (void)feature;
  return false;
#endif
}

SimdSetting detail::simd_setting_from_environment(const char* value, std::string& warning) {
  warning.clear();
  try {
    return parse_simd_setting(value);
  } catch (const Error& e) {
    warning = std::string(e.what()) + "; using \"native\"";
    return SimdSetting::Native;
  }
}

SimdSetting simd_setting() {
  static const SimdSetting setting = [] {
    std::string warning;
    const SimdSetting s = detail::simd_setting_from_environment(std::getenv("ANIMKIT_SIMD"), warning);
    if (!warning.empty()) std::fprintf(stderr, "animkit: %s\n", warning.c_str());
    return s;
  }();
  return setting;
}

bool cpu_allows(CpuFeature feature) { return cpu_supports(feature) && simd_setting_allows(simd_setting(), feature); }

}  // namespace animkit
