# dvr_compare: image metrics, data-level metrics, reports.
file(GLOB DVR_COMPARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dvr_compare STATIC ${DVR_COMPARE_SOURCES})
target_link_libraries(dvr_compare PUBLIC dvr_core dvr_software PRIVATE ZLIB::ZLIB)
if(DVR_WITH_GL)
  target_link_libraries(dvr_compare PUBLIC dvr_gl)
endif()
