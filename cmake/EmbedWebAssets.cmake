# bondline_embed_web_assets(<target> NAMESPACE <ns> FILES <name>=<path> ...)
# Generates a translation unit holding each text file (HTML, CSS, JavaScript)
# with its content type and an ETag (the start of its SHA-256), so that the
# executable serves its web pages with no files beside it and no network. The
# generated file includes only `web_assets.hpp` (the WebAsset struct), which the
# target must have on its include path; no Beast.
function(bondline_embed_web_assets target)
  cmake_parse_arguments(EMBED "" "NAMESPACE" "FILES" ${ARGN})
  set(output ${CMAKE_CURRENT_BINARY_DIR}/${target}_web_assets.cpp)
  bondline_embed_with_script(${target} ${output} ${PROJECT_SOURCE_DIR}/cmake/EmbedWebAssetsScript.cmake
    "Embedding web assets into ${target}" "${EMBED_NAMESPACE}" "${EMBED_FILES}")
  # A vendored library is one literal longer than the 64 KiB ISO C++ asks compilers to support; GCC takes it.
  set_source_files_properties(${output} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
endfunction()
