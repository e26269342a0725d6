# dvr_gl: the OpenGL hardware path on offscreen Mesa (EGL surfaceless, OSMesa).
# glad 2 generates the GL 4.5 core loader at build time (--reproducible: no network).
set(DVR_GLAD_DIR ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(OUTPUT ${DVR_GLAD_DIR}/src/gl.c ${DVR_GLAD_DIR}/include/glad/gl.h
  COMMAND ${GLAD_EXECUTABLE} --api gl:core=4.5 --extensions "" --reproducible --quiet --out-path ${DVR_GLAD_DIR} c
  COMMENT "Generating the glad GL 4.5 core loader" VERBATIM)
add_library(dvr_glad STATIC ${DVR_GLAD_DIR}/src/gl.c)
set_target_properties(dvr_glad PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
target_include_directories(dvr_glad PUBLIC ${DVR_GLAD_DIR}/include)

file(GLOB DVR_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dvr_gl STATIC ${DVR_GL_SOURCES})
# glad is public: gl/objects.h (and tests that issue GL calls) include <glad/gl.h>. Splatting uses
# the software base's kernel, footprint table and splat order (software/splat_kernel.h, splatting.h).
# The coherent projection walks its cells on TBB's threads.
target_link_libraries(dvr_gl PUBLIC dvr_core dvr_software dvr_glad PRIVATE dvr_shaders TBB::tbb PkgConfig::EGL ${CMAKE_DL_LIBS})
# libOSMesa is opened on first use (gl/osmesa_library.h), not linked: it pulls in LLVM.
target_include_directories(dvr_gl PRIVATE ${OSMESA_INCLUDE_DIRS})
target_compile_definitions(dvr_gl PRIVATE EGL_NO_X11)

# gl/expected_differences.txt, compiled in (dvrcompare verify checks its measurements against it):
# <gl/expected_differences_text.h> holds dvr::gl::embedded::expected_differences.
set(DVR_EXPECTED_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/gl/expected_differences_text.h)
add_custom_command(OUTPUT ${DVR_EXPECTED_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${DVR_EXPECTED_HEADER}
          -DINPUTS=${CMAKE_CURRENT_SOURCE_DIR}/expected_differences.txt -DNAMESPACE=dvr::gl::embedded
          -P ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/expected_differences.txt ${PROJECT_SOURCE_DIR}/shaders/embed_shaders.cmake
  COMMENT "Embedding gl/expected_differences.txt" VERBATIM)
add_custom_target(dvr_gl_expected_differences DEPENDS ${DVR_EXPECTED_HEADER})
add_dependencies(dvr_gl dvr_gl_expected_differences)
target_include_directories(dvr_gl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Whatever links the GL path (dvr_compare, the dvrcompare command) may use it.
target_compile_definitions(dvr_gl INTERFACE DVR_WITH_GL)
