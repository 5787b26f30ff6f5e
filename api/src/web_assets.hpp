#pragma once
// The dashboard's files (api/dashboard/ and the vendored Chart.js), built into
// bondline_api by cmake/EmbedWebAssets.cmake: served by the Router at `/` and
// `/dashboard/<name>`, with no file beside the executable and no network.
#include <cstddef>
#include <string_view>

namespace bondline::api::dashboard {

struct WebAsset {
  std::string_view name;          // "index.html", "dashboard.js", ...
  std::string_view content_type;  // "text/html; charset=utf-8", ...
  std::string_view etag;          // a strong ETag, quoted: the start of the file's SHA-256
  std::string_view body;
};

// Null when no asset has that name.
const WebAsset* findWebAsset(std::string_view name);
std::size_t webAssetCount();
const WebAsset& webAsset(std::size_t index);

}  // namespace bondline::api::dashboard
