#include "camera_intrinsics_file.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

namespace bondline::apps {
namespace {

constexpr int kLargestSide = 65535;  // a PNG dimension far beyond any depth camera

// A value as the user wrote it, for "got ..." in a reason.
std::string shown(const nlohmann::json& value) { return value.dump(); }

class IntrinsicsReader {
 public:
  explicit IntrinsicsReader(const nlohmann::json& object) : object_(object) {}

  std::optional<int> side(const char* key) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) return std::nullopt;
    if (!value->is_number_integer() || value->get<long long>() < 1 || value->get<long long>() > kLargestSide) {
      add(key, "must be a whole number of pixels in 1.." + std::to_string(kLargestSide) + ", got " + shown(*value));
      return std::nullopt;
    }
    return value->get<int>();
  }

  std::optional<double> focal(const char* key) {
    const std::optional<double> value = number(key);
    if (value && !(*value > 0.0)) {
      add(key, "must be > 0 pixels, got " + shown(object_.at(key)));
      return std::nullopt;
    }
    return value;
  }

  // The principal point lies on the image: 0..side pixels.
  std::optional<double> principal(const char* key, std::optional<int> side, const char* side_key) {
    const std::optional<double> value = number(key);
    if (value && side && (*value < 0.0 || *value > *side)) {
      add(key, "must be within 0.." + std::to_string(*side) + " (the image " + side_key + "), got " +
                   shown(object_.at(key)));
      return std::nullopt;
    }
    return value;
  }

  void rejectUnknownKeys() {
    static constexpr std::string_view kKeys[] = {"fx", "fy", "cx", "cy", "width", "height"};
    for (const auto& [key, value] : object_.items()) {
      bool known = false;
      for (const std::string_view name : kKeys) known = known || key == name;
      if (known) continue;
      if (key == "ppx" || key == "ppy") {
        add(key, std::string("unknown key; librealsense's ") + key + " is " + (key == "ppx" ? "cx" : "cy") + " here");
      } else {
        add(key, "unknown key (the file takes fx, fy, cx, cy, width, height)");
      }
    }
  }

  const std::vector<FieldIssue>& issues() const { return issues_; }

 private:
  const nlohmann::json* find(const char* key) {
    const auto found = object_.find(key);
    if (found == object_.end()) {
      add(key, "required");
      return nullptr;
    }
    return &*found;
  }

  std::optional<double> number(const char* key) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) return std::nullopt;
    if (!value->is_number()) {
      add(key, "must be a number, got " + shown(*value));
      return std::nullopt;
    }
    return value->get<double>();
  }

  void add(const std::string& key, std::string reason) { issues_.push_back(FieldIssue{key, std::move(reason)}); }

  const nlohmann::json& object_;
  std::vector<FieldIssue> issues_;
};

}  // namespace

Result<CameraIntrinsics, IntrinsicsFileCode> parseIntrinsics(const std::string& text, const std::string& source) {
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    // nlohmann's message starts with its exception's id: "[json.exception.parse_error.101] parse error at ...".
    const std::string_view message = error.what();
    const std::size_t bracket = message.find("] ");
    const std::string_view problem = bracket == std::string_view::npos ? message : message.substr(bracket + 2);
    return failure(IntrinsicsFileCode::invalid, source + ": not valid JSON (" + std::string(problem) + ")");
  }
  if (!object.is_object()) {
    return failure(IntrinsicsFileCode::invalid,
                   source + ": expected a JSON object with fx, fy, cx, cy, width, height; got " +
                       std::string(object.type_name()));
  }
  IntrinsicsReader reader(object);
  CameraIntrinsics intrinsics;
  const std::optional<int> width = reader.side("width");
  const std::optional<int> height = reader.side("height");
  const std::optional<double> fx = reader.focal("fx");
  const std::optional<double> fy = reader.focal("fy");
  const std::optional<double> cx = reader.principal("cx", width, "width");
  const std::optional<double> cy = reader.principal("cy", height, "height");
  reader.rejectUnknownKeys();
  if (!reader.issues().empty()) {
    return failure(IntrinsicsFileCode::invalid, source + ": " + joinFieldIssues(reader.issues()), reader.issues());
  }
  intrinsics.width = *width;
  intrinsics.height = *height;
  intrinsics.fx = *fx;
  intrinsics.fy = *fy;
  intrinsics.cx = *cx;
  intrinsics.cy = *cy;
  return intrinsics;
}

Result<CameraIntrinsics, IntrinsicsFileCode> readIntrinsicsFile(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    return failure(IntrinsicsFileCode::cannot_read,
                   path + (std::filesystem::exists(path, error) ? ": not a regular file" : ": no such file"));
  }
  std::ifstream file(path);
  if (!file) return failure(IntrinsicsFileCode::cannot_read, path + ": cannot open the file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) return failure(IntrinsicsFileCode::cannot_read, path + ": cannot read the file");
  return parseIntrinsics(text.str(), path);
}

}  // namespace bondline::apps
