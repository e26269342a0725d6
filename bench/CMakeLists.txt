# Google Benchmark programs (speed is measured here, never in tests).
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(_src ${_bench_sources})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE dvr_compare dvr_software dvr_core benchmark::benchmark TBB::tbb)
  target_compile_definitions(${_name} PRIVATE DVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
