# dvr_software: the base algorithm (procedures project and composite sub-volume).
file(GLOB DVR_SOFTWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dvr_software STATIC ${DVR_SOFTWARE_SOURCES})
target_link_libraries(dvr_software PUBLIC dvr_core PRIVATE TBB::tbb)
