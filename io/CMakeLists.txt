# dvr_io: the project's own image files (EXR through OpenEXR, PNG through libpng), light to load.
# OpenImageIO, for reading images of other formats, is the separate module dvr_oiio_reader, loaded
# on first use by io/foreign_image.cpp (see docs/dependencies.md).
add_library(dvr_oiio_reader MODULE oiio_reader.cpp)
target_include_directories(dvr_oiio_reader PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dvr_oiio_reader PRIVATE OpenImageIO::OpenImageIO)

add_library(dvr_io STATIC written_file.cpp exr_file.cpp png_file.cpp foreign_image.cpp)
target_link_libraries(dvr_io PUBLIC dvr_core PRIVATE OpenEXR::OpenEXR PNG::PNG ${CMAKE_DL_LIBS})
add_dependencies(dvr_io dvr_oiio_reader)
target_compile_definitions(dvr_io PRIVATE DVR_OIIO_READER_PATH="$<TARGET_FILE:dvr_oiio_reader>"
  DVR_OIIO_READER_NAME="$<TARGET_FILE_NAME:dvr_oiio_reader>")
