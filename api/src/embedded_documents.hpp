#pragma once
// Files built into bondline_api by cmake/EmbedFiles.cmake (docs/openapi.json).
#include <cstddef>
#include <string_view>

namespace bondline::api::embedded {
std::string_view embeddedFile(std::string_view name);
std::string_view embeddedFileName(std::size_t index);
std::size_t embeddedFileCount();
}  // namespace bondline::api::embedded
