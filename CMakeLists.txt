cmake_minimum_required(VERSION 3.25)
project(dvrcompare VERSION 0.1.0 LANGUAGES C CXX)

# dvrcompare: explains why two direct volume rendering images differ (Kim & Pang's
# projection-based data level comparison). One library per top-level folder:
#   dvr_core <- dvr_io, dvr_software, dvr_gl <- dvr_compare <- dvrcompare (apps/)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DVR_BUILD_TESTS "Build the test suite" ON)
option(DVR_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(DVR_WITH_GL "Build the OpenGL hardware path (OSMesa, EGL)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DvrDependencies)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(software)
if(DVR_WITH_GL)
  add_subdirectory(shaders)
  add_subdirectory(gl)
endif()
add_subdirectory(compare)
add_subdirectory(apps)

if(DVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DVR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
