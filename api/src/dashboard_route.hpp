#pragma once
// The Router's answer for the dashboard's files (web_assets.hpp): `/` and
// `/index.html` are the page, `/dashboard/<name>` its scripts and styles.
#include <optional>
#include <string>
#include <vector>

#include "bondline/api/router.hpp"

namespace bondline::api {

// Nullopt when `path` (the target's decoded segments) names no dashboard file.
// For GET and HEAD (the Router's table refuses other methods); 304 when
// If-None-Match names the file's ETag.
std::optional<HttpResponse> dashboardFileResponse(const std::vector<std::string>& path, const HttpRequest& request);

}  // namespace bondline::api
