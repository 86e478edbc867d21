# Embeds every GLSL file under shaders/ into the engine, so binaries run from anywhere;
# ShaderLibrary can still read them from disk when given a folder (live reload).
set(SINEW_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_shaders.cmake)

function(sinew_embed_shaders target shader_dir)
  file(GLOB_RECURSE shader_files CONFIGURE_DEPENDS ${shader_dir}/*.glsl ${shader_dir}/*.vert ${shader_dir}/*.frag)
  set(output ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DSHADER_DIR=${shader_dir} -DOUTPUT=${output} -P ${SINEW_EMBED_SCRIPT}
    DEPENDS ${shader_files} ${SINEW_EMBED_SCRIPT}
    COMMENT "Embedding shaders"
    VERBATIM)
  target_sources(${target} PRIVATE ${output})
endfunction()
