# Writes OUTPUT: one `inline constexpr const char *NAME = R"glsl(...)glsl";` per file in INPUTS
# (file names separated by "|").
string(REPLACE "|" ";" INPUTS "${INPUTS}")
set(_content "// Generated from shaders/*.glsl by embed_shaders.cmake; do not edit.\n#pragma once\nnamespace dvr::shaders {\n")
foreach(_file ${INPUTS})
  get_filename_component(_name ${_file} NAME_WE)
  file(READ ${_file} _source)
  string(APPEND _content "inline constexpr const char *${_name} = R\"glsl(${_source})glsl\";\n")
endforeach()
string(APPEND _content "}  // namespace dvr::shaders\n")
file(WRITE ${OUTPUT}.tmp "${_content}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
