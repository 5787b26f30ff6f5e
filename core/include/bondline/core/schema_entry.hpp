#pragma once
#include <string>

namespace bondline {

// One declared configuration key, as listed by `bondline config schema`.
struct SchemaEntry {
  std::string path;
  std::string type;
  std::string unit;
  std::string default_text;
  std::string range_text;
  std::string description;
};

}  // namespace bondline
