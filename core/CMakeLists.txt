# dvr_core: the model (volume, transfer function, view, spec, images). No rendering here.
file(GLOB DVR_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dvr_core STATIC ${DVR_CORE_SOURCES})
target_include_directories(dvr_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dvr_core PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE dvr::teem dvr::nifti ZLIB::ZLIB BZip2::BZip2 pugixml::pugixml)
