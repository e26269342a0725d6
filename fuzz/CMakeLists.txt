# The fuzz targets (fuzz_targets.h). dvr_fuzz_targets is built with the test suite, which replays the
# inputs kept under tests/fuzz/; with DVR_BUILD_FUZZERS (clang only) each target also becomes a
# libFuzzer program, fuzz_<name> (scripts/fuzz.sh builds and runs them; docs/reliability.md).
set(DVR_FUZZ_TARGETS nrrd nifti raw condition spec study)
add_library(dvr_fuzz_targets STATIC fuzz_support.cpp)
foreach(_target ${DVR_FUZZ_TARGETS})
  target_sources(dvr_fuzz_targets PRIVATE fuzz_${_target}.cpp)
endforeach()
target_link_libraries(dvr_fuzz_targets PUBLIC dvr_compare dvr_core)

if(DVR_BUILD_FUZZERS)
  foreach(_target ${DVR_FUZZ_TARGETS})
    add_executable(fuzz_${_target} libfuzzer_entry.cpp)
    target_compile_definitions(fuzz_${_target} PRIVATE DVR_FUZZ_TARGET=fuzz_${_target})
    target_link_libraries(fuzz_${_target} PRIVATE dvr_fuzz_targets)
    target_link_options(fuzz_${_target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  list(TRANSFORM DVR_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE _programs)
  add_custom_target(fuzzers DEPENDS ${_programs})
endif()
