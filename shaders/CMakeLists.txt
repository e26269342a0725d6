# GLSL sources compiled into the binary: every shaders/*.glsl becomes a string in
# ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.h (namespace dvr::shaders, name = file stem).
file(GLOB DVR_SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
set(DVR_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders/shader_sources.h)
# The file list travels with "|" between names: a ";" would split the shell command.
string(REPLACE ";" "|" _shader_file_list "${DVR_SHADER_FILES}")
add_custom_command(OUTPUT ${DVR_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${DVR_SHADER_HEADER} "-DINPUTS=${_shader_file_list}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${DVR_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders" VERBATIM)
add_custom_target(dvr_shader_sources DEPENDS ${DVR_SHADER_HEADER})
add_library(dvr_shaders INTERFACE)
add_dependencies(dvr_shaders dvr_shader_sources)
target_include_directories(dvr_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
