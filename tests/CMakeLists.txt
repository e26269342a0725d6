# One GoogleTest binary per library (tests/<folder>/*_test.cpp), all run by ctest.
include(GoogleTest)
set(DVR_TEST_DATA_DIR ${PROJECT_SOURCE_DIR}/data)
function(dvr_add_test_binary name folder)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT _sources)
    return()
  endif()
  add_executable(${name} ${_sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE DVR_TEST_DATA_DIR="${DVR_TEST_DATA_DIR}"
    DVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" DVR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "EGL_LOG_LEVEL=fatal")
endfunction()
dvr_add_test_binary(core_tests core dvr_core BZip2::BZip2)
dvr_add_test_binary(io_tests io dvr_io dvr_core OpenEXR::OpenEXR ZLIB::ZLIB OpenImageIO::OpenImageIO)
dvr_add_test_binary(software_tests software dvr_software dvr_core TBB::tbb)
if(DVR_WITH_GL)
  dvr_add_test_binary(gl_tests gl dvr_gl dvr_software dvr_core)
endif()
dvr_add_test_binary(compare_tests compare dvr_compare dvr_software dvr_core)
# The command line, end to end (bad input, output directories).
file(GLOB _app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
if(_app_tests)
  dvr_add_test_binary(apps_tests apps dvr_io dvr_core)
  add_dependencies(apps_tests dvrcompare)
  target_compile_definitions(apps_tests PRIVATE DVRCOMPARE_EXE="$<TARGET_FILE:dvrcompare>")
endif()
# Inputs kept from fuzzing (tests/fuzz/<target>/), replayed through the fuzz targets.
dvr_add_test_binary(fuzz_tests fuzz dvr_fuzz_targets dvr_core)
# The documents generated from the spec's description are current (scripts/generate_docs.sh writes them).
add_test(NAME docs_spec_schema_current
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:dvrcompare>;schema;spec"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/spec.schema.json -P ${PROJECT_SOURCE_DIR}/cmake/check_generated.cmake)
add_test(NAME docs_spec_md_current
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:dvrcompare>;schema;spec;--markdown"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/spec.md -P ${PROJECT_SOURCE_DIR}/cmake/check_generated.cmake)
add_test(NAME docs_study_schema_current
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:dvrcompare>;schema;study"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/study.schema.json -P ${PROJECT_SOURCE_DIR}/cmake/check_generated.cmake)
add_test(NAME docs_study_md_current
  COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:dvrcompare>;schema;study;--markdown"
    -DEXPECTED=${PROJECT_SOURCE_DIR}/docs/study_file.md -P ${PROJECT_SOURCE_DIR}/cmake/check_generated.cmake)
# Example specs validate against the schema; bad specs are refused by the schema and the reader alike.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME spec_schema_against_reader
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema/spec_schema_test.py
      ${PROJECT_SOURCE_DIR}/docs/spec.schema.json $<TARGET_FILE:dvrcompare> ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR}/spec_schema_test)
endif()
# The figures the docs quote (docs/paper_figures.md, docs/gallery.md and their pictures) are those of
# the current binary, times aside (scripts/check_figures.sh).
add_test(NAME docs_figures_current
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_figures.sh ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/check_figures)
set_tests_properties(docs_figures_current PROPERTIES TIMEOUT 1500)

# The Python module, end to end, with pytest (against the command's own files where they are compared).
if(DVR_WITH_PYTHON)
  add_test(NAME python_module
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_module PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DVRCOMPARE_EXE=$<TARGET_FILE:dvrcompare>;DVR_SOURCE_DIR=${PROJECT_SOURCE_DIR};EGL_LOG_LEVEL=fatal"
    TIMEOUT 600)
endif()
