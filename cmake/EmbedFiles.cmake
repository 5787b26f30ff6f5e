# bondline_embed_files(<target> NAMESPACE <ns> FILES <name>=<path> ...)
# Generates a translation unit that holds each file's text as a string, so the
# executable carries its default configuration and runs with no files beside it.
function(bondline_embed_files target)
  cmake_parse_arguments(EMBED "" "NAMESPACE" "FILES" ${ARGN})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp)
  set(inputs)
  foreach(entry IN LISTS EMBED_FILES)
    string(REPLACE "=" ";" pair ${entry})
    list(GET pair 1 path)
    list(APPEND inputs ${path})
  endforeach()
  # A ';' would split the argument on the command line: pass the list with '|'.
  string(REPLACE ";" "|" files_argument "${EMBED_FILES}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DNAMESPACE=${EMBED_NAMESPACE}
            "-DFILES=${files_argument}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedFilesScript.cmake
    DEPENDS ${inputs} ${PROJECT_SOURCE_DIR}/cmake/EmbedFilesScript.cmake
    COMMENT "Embedding configuration files into ${target}"
    VERBATIM)
  target_sources(${target} PRIVATE ${output})
endfunction()
