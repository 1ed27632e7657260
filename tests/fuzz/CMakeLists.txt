# Fuzzing of every reader of hostile input (fuzz_inputs.hpp): a bounded,
# seeded mutation harness run with the unit tests (labels unit and fuzz),
# and, with clang (`cmake --preset fuzz`), libFuzzer targets on the same checks.
add_library(flocktrack_fuzz_inputs STATIC fuzz_inputs.cpp)
target_link_libraries(flocktrack_fuzz_inputs
  PUBLIC flocktrack::world flocktrack::agent flocktrack::io
  PRIVATE flocktrack::options)
target_compile_definitions(flocktrack_fuzz_inputs PRIVATE FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(fuzz_unit_tests fuzz_test.cpp)
target_include_directories(fuzz_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../io)
target_link_libraries(fuzz_unit_tests PRIVATE flocktrack_fuzz_inputs flocktrack::world flocktrack::io
                                              GTest::gtest_main flocktrack::options)
target_compile_definitions(fuzz_unit_tests PRIVATE FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fuzz_unit_tests PROPERTIES LABELS "unit;fuzz" TIMEOUT 120 DISCOVERY_TIMEOUT 60)

# libFuzzer targets: only where the compiler links -fsanitize=fuzzer (clang).
option(FLOCKTRACK_LIBFUZZER "Build the libFuzzer targets (clang's -fsanitize=fuzzer)" OFF)
if(FLOCKTRACK_LIBFUZZER)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=fuzzer)
  check_cxx_source_compiles(
    "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
    FLOCKTRACK_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT FLOCKTRACK_HAVE_LIBFUZZER)
    message(WARNING "FLOCKTRACK_LIBFUZZER: ${CMAKE_CXX_COMPILER_ID} cannot link -fsanitize=fuzzer; no libFuzzer targets")
  else()
    foreach(target scenario scenario_wire initial_csv record inbox control)
      add_executable(fuzz_${target} libfuzzer/fuzz_target.cpp)
      target_compile_definitions(fuzz_${target} PRIVATE FLOCKTRACK_FUZZ_${target}
                                                        FLOCKTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
      target_link_libraries(fuzz_${target} PRIVATE flocktrack_fuzz_inputs flocktrack::options)
      target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    endforeach()
  endif()
endif()
