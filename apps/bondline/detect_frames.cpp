#include "detect_frames.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "bondline/image_io/png_file.hpp"

namespace bondline::apps {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kColorSuffix = "_color.png";
constexpr std::string_view kDepthSuffix = "_depth.png";
constexpr std::string_view kPngExtension = ".png";
constexpr std::size_t kProblemsShown = 20;

constexpr const char* kConventions =
    "expected <stem>_color.png with <stem>_depth.png, or subfolders color/ and depth/ with the same file names";

bool isDigit(char c) { return c >= '0' && c <= '9'; }

bool endsWith(std::string_view text, std::string_view suffix) {
  return text.size() > suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

// Compares two runs of digits by value: leading zeros dropped, then the longer
// is larger, then digit by digit.
int compareDigitRuns(std::string_view a, std::string_view b) {
  const auto trimmed = [](std::string_view run) {
    const std::size_t first = run.find_first_not_of('0');
    return first == std::string_view::npos ? std::string_view{} : run.substr(first);
  };
  const std::string_view x = trimmed(a);
  const std::string_view y = trimmed(b);
  if (x.size() != y.size()) return x.size() < y.size() ? -1 : 1;
  const int digits = x.compare(y);
  return digits < 0 ? -1 : (digits > 0 ? 1 : 0);
}

int naturalCompare(std::string_view a, std::string_view b) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < a.size() && j < b.size()) {
    if (isDigit(a[i]) && isDigit(b[j])) {
      const std::size_t a_end = std::find_if_not(a.begin() + i, a.end(), isDigit) - a.begin();
      const std::size_t b_end = std::find_if_not(b.begin() + j, b.end(), isDigit) - b.begin();
      if (const int runs = compareDigitRuns(a.substr(i, a_end - i), b.substr(j, b_end - j)); runs != 0) return runs;
      i = a_end;
      j = b_end;
      continue;
    }
    if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]) ? -1 : 1;
    ++i;
    ++j;
  }
  if (i < a.size()) return 1;
  if (j < b.size()) return -1;
  return 0;
}

Status<FrameInputCode> badInput(std::string message) { return failure(FrameInputCode::bad_input, std::move(message)); }

// Regular files (or links to them) directly in `folder`, by name.
Result<std::vector<std::string>, FrameInputCode> fileNames(const fs::path& folder) {
  std::vector<std::string> names;
  std::error_code error;
  fs::directory_iterator entries(folder, error);
  if (error) return badInput(folder.string() + ": cannot list the folder (" + error.message() + ")");
  for (const fs::directory_entry& entry : entries) {
    if (entry.is_regular_file(error)) names.push_back(entry.path().filename().string());
  }
  return names;
}

void sortPairs(std::vector<FramePair>& pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const FramePair& a, const FramePair& b) { return naturalLess(a.name, b.name); });
}

// A PNG that is not part of the convention is counted (a user may have named
// frames otherwise); other files (intrinsics.json, notes) are not frames.
void ignore(FrameListing& listing, const fs::path& file) {
  if (file.extension() != kPngExtension) return;
  if (listing.ignored_files++ == 0) listing.first_ignored_file = file.string();
}

Result<FrameListing, FrameInputCode> listSubfolders(const fs::path& folder) {
  Result<std::vector<std::string>, FrameInputCode> colors = fileNames(folder / "color");
  if (!colors.ok()) return std::move(colors).status();
  Result<std::vector<std::string>, FrameInputCode> depths = fileNames(folder / "depth");
  if (!depths.ok()) return std::move(depths).status();
  FrameListing listing;
  std::vector<std::string> problems;
  const auto isPng = [](const std::string& name) { return endsWith(name, kPngExtension); };
  std::vector<std::string> depth_names;
  for (const std::string& name : depths.value()) {
    if (isPng(name)) depth_names.push_back(name);
    else ignore(listing, folder / "depth" / name);
  }
  std::sort(depth_names.begin(), depth_names.end());
  for (const std::string& name : colors.value()) {
    if (!isPng(name)) {
      ignore(listing, folder / "color" / name);
      continue;
    }
    const fs::path color = folder / "color" / name;
    const fs::path depth = folder / "depth" / name;
    if (!std::binary_search(depth_names.begin(), depth_names.end(), name)) {
      problems.push_back(color.string() + ": no depth image " + depth.string());
      continue;
    }
    listing.pairs.push_back(FramePair{name.substr(0, name.size() - kPngExtension.size()), color.string(), depth.string()});
  }
  std::vector<std::string> color_names;
  for (const FramePair& pair : listing.pairs) color_names.push_back(fs::path(pair.color_path).filename().string());
  std::sort(color_names.begin(), color_names.end());
  for (const std::string& name : depth_names) {
    if (!std::binary_search(color_names.begin(), color_names.end(), name)) {
      problems.push_back((folder / "depth" / name).string() + ": no colour image " + (folder / "color" / name).string());
    }
  }
  if (!problems.empty()) {
    std::sort(problems.begin(), problems.end());
    std::string message;
    for (const std::string& problem : problems) message += (message.empty() ? "" : "\n") + problem;
    return badInput(message);
  }
  sortPairs(listing.pairs);
  return listing;
}

Result<FrameListing, FrameInputCode> listSuffixed(const fs::path& folder, const std::vector<std::string>& names) {
  FrameListing listing;
  std::map<std::string, std::string> colors;  // stem -> file name
  std::map<std::string, std::string> depths;
  for (const std::string& name : names) {
    if (endsWith(name, kColorSuffix)) {
      colors[name.substr(0, name.size() - kColorSuffix.size())] = name;
    } else if (endsWith(name, kDepthSuffix)) {
      depths[name.substr(0, name.size() - kDepthSuffix.size())] = name;
    } else {
      ignore(listing, folder / name);
    }
  }
  std::string problems;
  const auto problem = [&problems](const std::string& text) { problems += (problems.empty() ? "" : "\n") + text; };
  for (const auto& [stem, name] : colors) {
    const fs::path depth = folder / (stem + std::string(kDepthSuffix));
    if (!depths.contains(stem)) {
      problem((folder / name).string() + ": no depth image " + depth.string());
      continue;
    }
    listing.pairs.push_back(FramePair{stem, (folder / name).string(), depth.string()});
  }
  for (const auto& [stem, name] : depths) {
    if (!colors.contains(stem)) {
      problem((folder / name).string() + ": no colour image " + (folder / (stem + std::string(kColorSuffix))).string());
    }
  }
  if (!problems.empty()) return badInput(problems);
  sortPairs(listing.pairs);
  return listing;
}

// One field of a list line: a double-quoted path, or a run without blanks.
std::optional<std::string> nextField(std::string_view line, std::size_t& at, bool& unterminated) {
  while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
  if (at >= line.size()) return std::nullopt;
  if (line[at] == '"') {
    const std::size_t close = line.find('"', at + 1);
    if (close == std::string_view::npos) {
      unterminated = true;
      return std::nullopt;
    }
    std::string field(line.substr(at + 1, close - at - 1));
    at = close + 1;
    return field;
  }
  const std::size_t end = line.find_first_of(" \t", at);
  std::string field(line.substr(at, end == std::string_view::npos ? std::string_view::npos : end - at));
  at = end == std::string_view::npos ? line.size() : end;
  return field;
}

std::string frameNameOf(const std::string& color_path) {
  std::string stem = fs::path(color_path).stem().string();
  constexpr std::string_view kColor = "_color";
  if (stem.size() > kColor.size() && std::string_view(stem).substr(stem.size() - kColor.size()) == kColor) {
    stem.resize(stem.size() - kColor.size());
  }
  return stem;
}

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

}  // namespace

bool naturalLess(std::string_view a, std::string_view b) {
  const int natural = naturalCompare(a, b);
  return natural != 0 ? natural < 0 : a < b;
}

Result<FrameListing, FrameInputCode> listFrameFolder(const std::string& folder) {
  std::error_code error;
  if (!fs::exists(folder, error)) return badInput(folder + ": no such folder");
  if (!fs::is_directory(folder, error)) return badInput(folder + ": not a folder (a list of pairs is --frame-list)");
  const fs::path root(folder);
  Result<std::vector<std::string>, FrameInputCode> names = fileNames(root);
  if (!names.ok()) return std::move(names).status();
  const bool subfolders = fs::is_directory(root / "color", error) && fs::is_directory(root / "depth", error);
  Result<FrameListing, FrameInputCode> listing = FrameListing{};
  if (subfolders) {
    const bool suffixed = std::any_of(names.value().begin(), names.value().end(), [](const std::string& name) {
      return endsWith(name, kColorSuffix) || endsWith(name, kDepthSuffix);
    });
    if (suffixed) {
      return badInput(folder + ": has color/ and depth/ subfolders and *_color.png or *_depth.png files; "
                               "keep one of the two conventions");
    }
    listing = listSubfolders(root);
  } else {
    listing = listSuffixed(root, names.value());
  }
  if (listing.ok() && listing.value().pairs.empty()) {
    return badInput(folder + ": no colour/depth pairs (" + kConventions + ")");
  }
  return listing;
}

Result<FrameListing, FrameInputCode> readFrameList(const std::string& list_path) {
  std::error_code error;
  if (!fs::exists(list_path, error)) return badInput(list_path + ": no such file");
  if (fs::is_directory(list_path, error)) return badInput(list_path + ": is a folder (a folder of pairs is --frames)");
  std::ifstream file(list_path);
  if (!file) return badInput(list_path + ": cannot open the file");
  const fs::path base = fs::path(list_path).parent_path();
  const auto resolved = [&base](const std::string& path) {
    const fs::path given(path);
    return (given.is_absolute() || base.empty() ? given : base / given).string();
  };
  FrameListing listing;
  std::string problems;
  std::string line;
  int line_number = 0;
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a list written on Windows
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<std::string> fields;
    std::size_t at = 0;
    bool unterminated = false;
    while (std::optional<std::string> field = nextField(line, at, unterminated)) fields.push_back(std::move(*field));
    const std::string where = list_path + ":" + std::to_string(line_number) + ": ";
    if (unterminated) {
      problems += (problems.empty() ? "" : "\n") + where + "a double quote is not closed";
    } else if (fields.size() != 2) {
      problems += (problems.empty() ? "" : "\n") + where + "expected two paths (colour, then depth), got " +
                  std::to_string(fields.size());
    } else {
      listing.pairs.push_back(FramePair{frameNameOf(fields[0]), resolved(fields[0]), resolved(fields[1])});
    }
  }
  if (file.bad()) return badInput(list_path + ": cannot read the file");
  if (!problems.empty()) return badInput(problems);
  if (listing.pairs.empty()) return badInput(list_path + ": no colour/depth pairs (one pair per line: colour path, depth path)");
  return listing;
}

Result<FrameSize, FrameInputCode> checkFrameHeaders(const std::vector<FramePair>& pairs, const FrameSize* expected) {
  std::vector<std::string> problems;
  std::optional<FrameSize> size;
  std::string size_source;
  if (expected != nullptr) {
    size = *expected;
    size_source = "the intrinsics are for ";
  }
  for (const FramePair& pair : pairs) {
    const Result<image_io::PngInfo, image_io::ImageIoCode> color = image_io::readPngInfo(pair.color_path);
    const Result<image_io::PngInfo, image_io::ImageIoCode> depth = image_io::readPngInfo(pair.depth_path);
    bool usable = true;
    const auto checked = [&problems, &usable](const Result<image_io::PngInfo, image_io::ImageIoCode>& info,
                                              const std::string& path, auto check) {
      if (!info.ok()) {
        problems.push_back(info.code() == image_io::ImageIoCode::cannot_open && !fs::exists(path)
                               ? path + ": no such file"
                               : info.message());
        usable = false;
        return;
      }
      if (const Status<image_io::ImageIoCode> format = check(path, info.value()); !format) {
        problems.push_back(format.message());
        usable = false;
      }
    };
    checked(color, pair.color_path, image_io::checkColorFormat);
    checked(depth, pair.depth_path, image_io::checkDepthFormat);
    if (!usable) continue;
    const image_io::PngInfo& c = color.value();
    const image_io::PngInfo& d = depth.value();
    if (c.width != d.width || c.height != d.height) {
      problems.push_back(pair.depth_path + ": is " + sizeText(d.width, d.height) + " but " + pair.color_path + " is " +
                         sizeText(c.width, c.height) + ": they must be aligned pixel for pixel");
      continue;
    }
    if (!size) {
      size = FrameSize{c.width, c.height};
      size_source = "the first frame " + pair.color_path + " is ";
    } else if (size->width != c.width || size->height != c.height) {
      problems.push_back(pair.color_path + ": is " + sizeText(c.width, c.height) + " but " + size_source +
                         sizeText(size->width, size->height));
    }
  }
  if (problems.empty()) return size.value_or(FrameSize{});
  std::string message;
  for (std::size_t i = 0; i < std::min(problems.size(), kProblemsShown); ++i) {
    message += (i ? "\n" : "") + problems[i];
  }
  if (problems.size() > kProblemsShown) {
    message += "\n... and " + std::to_string(problems.size() - kProblemsShown) + " more problem(s)";
  }
  return badInput(message);
}

}  // namespace bondline::apps
