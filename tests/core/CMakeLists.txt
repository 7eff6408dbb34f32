# One GoogleTest executable for the whole core; each *_test.cpp under tests/core/<topic>/ joins it.
find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE ANIMKIT_CORE_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
add_executable(animkit_core_tests ${ANIMKIT_CORE_TEST_SOURCES})
target_link_libraries(animkit_core_tests PRIVATE animkit_core animkit_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(animkit_core_tests PRIVATE
  ANIMKIT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
# Two OpenMP threads: the machine has 2 cores.
gtest_discover_tests(animkit_core_tests
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS core ENVIRONMENT "OMP_NUM_THREADS=2")
# The whole binary twice more, each run one ctest entry, with the core's run-time kernel choice
# capped by ANIMKIT_SIMD (common/cpu_features.h): at most AVX2 + FMA, and the generic code only.
# A machine with AVX-512 then also tests the kernels that machines without it run.
foreach(simd avx2 none)
  add_test(NAME core.simd_${simd} COMMAND animkit_core_tests)
  set_tests_properties(core.simd_${simd} PROPERTIES
    LABELS core ENVIRONMENT "OMP_NUM_THREADS=2;ANIMKIT_SIMD=${simd}")
endforeach()
