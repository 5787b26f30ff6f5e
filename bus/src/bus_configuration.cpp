#include "bondline/bus/bus_configuration.hpp"

#include <cctype>
#include <fstream>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "bondline/bus/bus_error.hpp"

namespace bondline::bus {
namespace embedded {
std::string_view embeddedFile(std::string_view name);  // generated from configs/dds/
}  // namespace embedded

namespace {

std::string withoutComments(const std::string& xml) {
  std::string text;
  std::size_t position = 0;
  while (position < xml.size()) {
    const std::size_t start = xml.find("<!--", position);
    if (start == std::string::npos) {
      text.append(xml, position, std::string::npos);
      break;
    }
    text.append(xml, position, start - position);
    const std::size_t end = xml.find("-->", start + 4);
    if (end == std::string::npos) break;
    position = end + 3;
  }
  return text;
}

// The domain ids the <Domain> elements of `xml` name: "any" or digits, taken
// from the Id attribute or the legacy <Id> child. Empty when there is none.
std::vector<std::string> domainIds(const std::string& xml) {
  std::vector<std::string> ids;
  std::size_t position = 0;
  while ((position = xml.find("<Domain", position)) != std::string::npos) {
    const std::size_t name_end = position + 7;
    position = name_end;
    if (name_end >= xml.size()) break;
    const char next = xml[name_end];
    if (next != '>' && next != '/' && !std::isspace(static_cast<unsigned char>(next))) continue;  // e.g. <DomainX
    const std::size_t tag_end = xml.find('>', name_end);
    if (tag_end == std::string::npos) break;
    const std::string tag = xml.substr(name_end, tag_end - name_end);
    std::string id = "any";  // Cyclone's default for a Domain without an id
    for (const std::string attribute : {"Id=", "id=", "ID="}) {
      const std::size_t at = tag.find(attribute);
      if (at == std::string::npos || at + attribute.size() >= tag.size()) continue;
      const char quote = tag[at + attribute.size()];
      const std::size_t close = tag.find(quote, at + attribute.size() + 1);
      if (close != std::string::npos) id = tag.substr(at + attribute.size() + 1, close - at - attribute.size() - 1);
    }
    std::size_t child = tag_end + 1;
    while (child < xml.size() && std::isspace(static_cast<unsigned char>(xml[child]))) ++child;
    if (xml.compare(child, 4, "<Id>") == 0) {
      const std::size_t close = xml.find("</Id>", child + 4);
      if (close != std::string::npos) id = xml.substr(child + 4, close - child - 4);
    }
    ids.push_back(id);
  }
  return ids;
}

bool isDigits(const std::string& text) {
  if (text.empty()) return false;
  for (const char character : text) {
    if (!std::isdigit(static_cast<unsigned char>(character))) return false;
  }
  return true;
}

}  // namespace

BusConfiguration::BusConfiguration(std::string xml, std::string source, bool embedded_loopback)
    : xml_(std::move(xml)), source_(std::move(source)), embedded_loopback_(embedded_loopback) {}

BusConfiguration BusConfiguration::loopback() {
  const std::string_view text = embedded::embeddedFile("loopback");
  if (text.empty()) throw BusError("BusConfiguration::loopback", 0, "the embedded configuration is missing");
  return BusConfiguration(std::string(text), "embedded loopback configuration", true);
}

BusConfiguration BusConfiguration::fromFile(const std::filesystem::path& path) {
  std::ifstream file(path);
  if (!file) throw BusError("BusConfiguration::fromFile", 0, "cannot read '" + path.string() + "'");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  std::string text = buffer.str();
  // Cyclone takes a string that does not start with '<' for a list of file
  // names, so leading space or a byte-order mark would change its meaning.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  text.erase(0, first == std::string::npos ? text.size() : first);
  BusConfiguration configuration(std::move(text), path.string(), false);
  const std::string uncommented = withoutComments(configuration.xml_);
  if (uncommented.find("<CycloneDDS") == std::string::npos) {
    throw BusError("BusConfiguration::fromFile", 0, "'" + path.string() + "' is not a <CycloneDDS> configuration");
  }
  if (uncommented.find("<NetworkInterface") == std::string::npos) {
    throw BusError("BusConfiguration::fromFile", 0,
                   "'" + path.string() +
                       "' names no network interface (<Interfaces><NetworkInterface .../>): Cyclone would choose "
                       "one itself, usually the external one");
  }
  for (const std::string& id : domainIds(uncommented)) {
    if (id != "any" && !isDigits(id)) {
      throw BusError("BusConfiguration::fromFile", 0,
                     "'" + path.string() + "': <Domain> id '" + id + "' is neither \"any\" nor a number");
    }
  }
  return configuration;
}

BusConfiguration BusConfiguration::withTraceFile(const std::filesystem::path& path) const {
  const std::string text = path.string();
  if (text.empty() || text.find_first_of(",<>&\"'") != std::string::npos) {
    throw BusError("BusConfiguration::withTraceFile", 0,
                   "trace file path '" + text + "' is empty or contains one of , < > & \" '");
  }
  BusConfiguration traced = *this;
  traced.trace_fragment_ =
      "<Tracing><Category>config,info</Category><OutputFile>" + text + "</OutputFile></Tracing>";
  return traced;
}

std::optional<std::string> BusConfiguration::problemFor(std::uint32_t domain_id) const {
  const std::vector<std::string> ids = domainIds(withoutComments(xml_));
  bool applies = false;
  for (const std::string& id : ids) {
    if (id == "any" || id == std::to_string(domain_id)) applies = true;
  }
  if (!applies) {
    return source_ + " has no <Domain> element for domain " + std::to_string(domain_id) +
           " (Id=\"any\" or Id=\"" + std::to_string(domain_id) +
           "\"): Cyclone would use its defaults, which leave the machine";
  }
  return std::nullopt;
}

std::string BusConfiguration::domainConfigurationText() const {
  if (trace_fragment_.empty()) return xml_;
  return xml_ + "," + trace_fragment_;
}

}  // namespace bondline::bus
