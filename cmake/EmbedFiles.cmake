# bondline_embed_files(<target> NAMESPACE <ns> FILES <name>=<path> ...)
# Generates a translation unit that holds each file's text as a string, so the
# executable carries its default configuration and runs with no files beside it.
function(bondline_embed_files target)
  cmake_parse_arguments(EMBED "" "NAMESPACE" "FILES" ${ARGN})
  bondline_embed_with_script(${target} ${CMAKE_CURRENT_BINARY_DIR}/${target}_embedded.cpp
    ${PROJECT_SOURCE_DIR}/cmake/EmbedFilesScript.cmake "Embedding configuration files into ${target}"
    "${EMBED_NAMESPACE}" "${EMBED_FILES}")
endfunction()

# The generation step both embeddings share: `script` writes `output` from the
# <name>=<path> list `files`; the build reruns it when a file or the script changes.
function(bondline_embed_with_script target output script comment namespace files)
  set(inputs)
  foreach(entry IN LISTS files)
    string(REPLACE "=" ";" pair ${entry})
    list(GET pair 1 path)
    list(APPEND inputs ${path})
  endforeach()
  # A ';' would split the argument on the command line: pass the list with '|'.
  string(REPLACE ";" "|" files_argument "${files}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DNAMESPACE=${namespace} "-DFILES=${files_argument}" -P ${script}
    DEPENDS ${inputs} ${script}
    COMMENT "${comment}"
    VERBATIM)
  target_sources(${target} PRIVATE ${output})
endfunction()
