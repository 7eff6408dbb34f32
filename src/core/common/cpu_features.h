// May the core use CPU feature F? The one place that answers it, for every kernel the core
// chooses at run time (skinning, cloth forces, diagnostics, energy ledger, local/global local
// step, keyframe tracks).
//
// The answer combines what the processor supports (__builtin_cpu_supports; never anything off
// x86 or without GCC/Clang) with the environment variable ANIMKIT_SIMD, read once, at the first
// question of the process:
//
//   unset, empty or "native"  every feature the processor has (the default);
//   "avx2"                    at most AVX2 and FMA: no AVX-512 kernel;
//   "none"                    the generic (portable C++) kernels only.
//
// Values are matched exactly (lower case, no blanks). Any other value is not an error of the
// calling code and may be first read deep inside a parallel loop, where an exception cannot
// travel: the core then writes one line to stderr naming the variable, the value and the
// accepted values, and uses the native default. parse_simd_setting() is the throwing parser for
// callers that want to check a value themselves.
//
// The setting only lowers what the core uses; it never enables a feature the processor lacks.
// It lets a machine with AVX-512 test the kernels that machines without it run: the core test
// binary runs a second and a third time under ANIMKIT_SIMD=avx2 and ANIMKIT_SIMD=none.
#pragma once

#include <string>

namespace animkit {

/// Instruction-set extensions that some core kernels are compiled for.
enum class CpuFeature {
  Avx2,      // 256-bit integer and floating-point vectors (x86-64-v3)
  Fma,       // fused multiply-add (x86-64-v3)
  Avx512f,   // AVX-512 Foundation (x86-64-v4)
  Avx512vl,  // AVX-512 on 128- and 256-bit vectors (x86-64-v4)
};

/// What ANIMKIT_SIMD asks for: every feature the CPU has, at most AVX2 + FMA, or none.
enum class SimdSetting { Native, Avx2, None };

/// The setting an ANIMKIT_SIMD value names: nullptr (unset), "" or "native" -> Native, "avx2" ->
/// Avx2, "none" -> None. Throws animkit::Error naming ANIMKIT_SIMD, the value and the accepted
/// values for anything else.
SimdSetting parse_simd_setting(const char* value);

/// The name of a setting as ANIMKIT_SIMD spells it ("native", "avx2", "none").
const char* simd_setting_name(SimdSetting setting);

/// Whether `setting` lets the core use `feature` where the CPU has it: Native every feature,
/// Avx2 only Avx2 and Fma, None no feature.
bool simd_setting_allows(SimdSetting setting, CpuFeature feature);

/// Whether the processor supports `feature` (false off x86 and for compilers without
/// __builtin_cpu_supports).
bool cpu_supports(CpuFeature feature);

/// The setting in force: ANIMKIT_SIMD read at the first call of the process (see the top of this
/// header for an invalid value); the same answer afterwards.
SimdSetting simd_setting();

/// Whether the core may use `feature`: cpu_supports(feature) and simd_setting() allows it.
/// Dispatch sites cache the answer in a function-local static.
bool cpu_allows(CpuFeature feature);

namespace detail {
/// The setting simd_setting() takes for an ANIMKIT_SIMD value: parse_simd_setting(value), or
/// Native for an invalid value, with the message of parse_simd_setting's error and the default
/// taken in `warning` (empty when the value is valid).
SimdSetting simd_setting_from_environment(const char* value, std::string& warning);
}  // namespace detail

}  // namespace animkit
