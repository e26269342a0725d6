# The dvrcompare command. main.cpp holds the CLI11 parser alone (it is slow to compile); each
# subcommand lives in its own command_*.cpp.
file(GLOB DVR_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(dvrcompare ${DVR_APP_SOURCES})
target_link_libraries(dvrcompare PRIVATE dvr_compare dvr_io dvr_software dvr_core CLI11::CLI11 TBB::tbb)
