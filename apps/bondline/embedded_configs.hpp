#pragma once
// Configuration files compiled into the executable (see cmake/EmbedFiles.cmake).
#include <cstddef>
#include <string_view>

namespace bondline::embedded {

std::string_view embeddedFile(std::string_view name);  // empty when unknown
std::string_view embeddedFileName(std::size_t index);
std::size_t embeddedFileCount();

}  // namespace bondline::embedded
