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
option(DVR_BUILD_FUZZERS "Build the libFuzzer programs of fuzz/ (clang only; scripts/fuzz.sh)" OFF)
option(DVR_WITH_PYTHON "Build the Python module (pybind11; OFF by itself when pybind11 is not found)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DvrDependencies)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# No FMA contraction: the same spec gives the same bits for any thread count and with GCC or clang
# (docs/reliability.md). GCC's ISO mode does not contract; clang contracts within an expression by
# default, and on targets with FMA in the baseline (aarch64) both would change the rounding.
add_compile_options(-ffp-contract=off)

# Build type Sanitize: AddressSanitizer and UndefinedBehaviorSanitizer, with the debug checks of
# core/check.h (DVR_DCHECK) and assert() on; scripts/sanitize.sh builds and tests with it.
set(_dvr_sanitize "-O2 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined")
set(CMAKE_C_FLAGS_SANITIZE "${_dvr_sanitize} -DDVR_ENABLE_DCHECKS" CACHE STRING "C flags of the Sanitize build type")
set(CMAKE_CXX_FLAGS_SANITIZE "${_dvr_sanitize} -DDVR_ENABLE_DCHECKS" CACHE STRING "C++ flags of the Sanitize build type")
foreach(_kind EXE SHARED MODULE)
  set(CMAKE_${_kind}_LINKER_FLAGS_SANITIZE "-fsanitize=address,undefined" CACHE STRING "Linker flags of the Sanitize build type")
endforeach()

if(DVR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DVR_BUILD_FUZZERS needs clang (libFuzzer); e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage feedback for libFuzzer in every library, and the sanitizers that turn bugs into crashes.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(DVR_WITH_PYTHON AND (CMAKE_BUILD_TYPE STREQUAL "Sanitize" OR DVR_BUILD_FUZZERS))
  # A sanitized module would need the sanitizer runtime preloaded into the interpreter.
  message(STATUS "Sanitizer or fuzzer build: the Python module is not built")
  set(DVR_WITH_PYTHON OFF)
endif()
if(DVR_WITH_PYTHON)
  # Debian's interpreter, which has python3-numpy and python3-pytest (an earlier python3 on PATH, e.g.
  # pyenv's, may lack them). Give -DPython_EXECUTABLE=... to use another.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND AND Python_FOUND)
    # The libraries go into a shared module: position-independent code throughout.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    # Without it GCC treats every global function of -fPIC code as interposable and inlines none of
    # them within their translation unit; the executables would pay for the module.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      add_compile_options(-fno-semantic-interposition)
    endif()
  else()
    message(STATUS "pybind11 or Python not found: the Python module is not built (apt-get install pybind11-dev)")
    set(DVR_WITH_PYTHON OFF)
  endif()
endif()

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(software)
if(DVR_WITH_GL)
  add_subdirectory(shaders)
  add_subdirectory(gl)
endif()
add_subdirectory(compare)
add_subdirectory(apps)
if(DVR_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(DVR_BUILD_TESTS OR DVR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(DVR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DVR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
