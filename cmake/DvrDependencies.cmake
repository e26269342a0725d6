# Finds the Debian 12 packages dvrcompare uses (scripts/install-deps.sh installs them).
# The quirks handled here are recorded in docs/dependencies.md.
find_package(PkgConfig REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(BZip2 REQUIRED)
find_package(pugixml CONFIG REQUIRED)  # the .vti loader
find_package(Threads REQUIRED)

# OpenEXR and libpng write (and read) the project's own images; OpenImageIO only reads images of
# other formats, in a module loaded on first use (io/CMakeLists.txt).
find_package(OpenEXR CONFIG REQUIRED)
find_package(PNG REQUIRED)

# OpenImageIO: Debian's config lists a missing /usr/include/opencv4; drop it.
find_package(OpenImageIO CONFIG REQUIRED)
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
if(_oiio_inc)
  list(REMOVE_ITEM _oiio_inc /usr/include/opencv4)
  set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc}")
endif()

# teem (NRRD): its CMake config points at the build tree of the package; import by hand.
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(TEEM_LIBRARY teem REQUIRED)
add_library(dvr::teem UNKNOWN IMPORTED)
set_target_properties(dvr::teem PROPERTIES IMPORTED_LOCATION ${TEEM_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${TEEM_INCLUDE_DIR})

# nifti_clib: its CMake config fails at configure time; import by hand (niftiio, znz, zlib, m).
find_path(NIFTI_INCLUDE_DIR nifti1_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI_IO_LIBRARY niftiio REQUIRED)
find_library(NIFTI_ZNZ_LIBRARY znz REQUIRED)
add_library(dvr::nifti UNKNOWN IMPORTED)
set_target_properties(dvr::nifti PROPERTIES IMPORTED_LOCATION ${NIFTI_IO_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${NIFTI_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES "${NIFTI_ZNZ_LIBRARY};ZLIB::ZLIB;m")

if(DVR_WITH_GL)
  # pkg-config, never FindOpenGL: OpenGL::EGL drags libOpenGL onto the link line.
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  find_program(GLAD_EXECUTABLE glad REQUIRED)
endif()

if(DVR_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(DVR_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
endif()
