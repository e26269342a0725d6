# The dvrcompare Python module (pybind11): render, compare, probe, match, verify, study and tune over numpy, the same library
# functions the commands call. Built into build/python/; tested by ctest with pytest (python/tests).
pybind11_add_module(dvrcompare_python MODULE dvrcompare_module.cpp)
set_target_properties(dvrcompare_python PROPERTIES OUTPUT_NAME dvrcompare
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(dvrcompare_python PRIVATE dvr_compare dvr_io dvr_software dvr_core TBB::tbb)
# verify() renders OSMesa's second driver with the dvrcompare program; by default the one built here.
target_compile_definitions(dvrcompare_python PRIVATE DVR_BUILT_EXECUTABLE="$<TARGET_FILE:dvrcompare>")
if(DVR_WITH_GL)
  target_compile_definitions(dvrcompare_python PRIVATE DVR_WITH_GL)
endif()
