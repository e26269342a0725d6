# GLSL sources compiled into the binary: every shaders/*.glsl becomes a string in
# ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.h (namespace dvr::shaders, name = file stem).
file(GLOB DVR_SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
set(DVR_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders/shader_sources.h)
add_custom_command(OUTPUT ${DVR_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${DVR_SHADER_HEADER} "-DINPUTS=${DVR_SHADER_FILES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${DVR_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding GLSL shaders")
add_custom_target(dvr_shader_sources DEPENDS ${DVR_SHADER_HEADER})
add_library(dvr_shaders INTERFACE)
add_dependencies(dvr_shaders dvr_shader_sources)
target_include_directories(dvr_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/generated)
