#include "dashboard_route.hpp"

#include <cctype>
#include <string_view>

#include "web_assets.hpp"

namespace bondline::api {
namespace {

// The page may load and call only this server: no CDN, no inline script, no frames.
constexpr const char* kDashboardSecurityPolicy =
    "default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data:; connect-src 'self'; "
    "frame-ancestors 'none'; base-uri 'none'; form-action 'none'";

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

// If-None-Match: "*" or a list of (possibly weak) entity tags; weak comparison.
bool namesEntityTag(std::string_view if_none_match, std::string_view etag) {
  while (!if_none_match.empty()) {
    const std::size_t comma = if_none_match.find(',');
    std::string_view candidate = trimmed(if_none_match.substr(0, comma));
    if_none_match = comma == std::string_view::npos ? std::string_view() : if_none_match.substr(comma + 1);
    if (candidate.substr(0, 2) == "W/") candidate.remove_prefix(2);
    if (candidate == "*" || candidate == etag) return true;
  }
  return false;
}

const dashboard::WebAsset* assetFor(const std::vector<std::string>& path) {
  if (path.size() == 1 && (path[0].empty() || path[0] == "index.html")) return dashboard::findWebAsset("index.html");
  if (path.size() == 2 && path[0] == "dashboard" && !path[1].empty()) return dashboard::findWebAsset(path[1]);
  return nullptr;
}

}  // namespace

std::optional<HttpResponse> dashboardFileResponse(const std::vector<std::string>& path, const HttpRequest& request) {
  const dashboard::WebAsset* asset = assetFor(path);
  if (!asset) return std::nullopt;
  // Revalidated on every load (no-cache): a new build's page shows at once, an unchanged one costs a 304.
  HttpResponse response;
  response.content_type = std::string(asset->content_type);
  if (namesEntityTag(request.if_none_match, asset->etag)) {
    response.status = 304;
  } else {
    response.body = std::string(asset->body);
  }
  response.headers = {{"ETag", std::string(asset->etag)},
                      {"Cache-Control", "no-cache"},
                      {"X-Content-Type-Options", "nosniff"},
                      {"Referrer-Policy", "no-referrer"},
                      {"Content-Security-Policy", kDashboardSecurityPolicy}};
  return response;
}

}  // namespace bondline::api
