#pragma once
// The Cyclone DDS configuration a bus domain is created with. There are only
// two sources, both explicit:
//  - loopback(): the configuration compiled into the library
//    (configs/dds/loopback.xml): interface `lo` only, no multicast, unicast
//    discovery of 127.0.0.1, up to 31 participants per domain on this host.
//    Nothing leaves the machine. This is the default everywhere.
//  - fromFile(path): a file the user names for a deployment over several
//    machines (docs/DDS.md). It is checked before use (see below).
// The CYCLONEDDS_URI environment variable is never consulted: the domain is
// created with dds_create_domain and exactly this text, before any participant.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace bondline::bus {

class BusConfiguration {
 public:
  static BusConfiguration loopback();

  // Reads the file now; throws BusError when it cannot be read or is unsafe:
  // it must be a <CycloneDDS> document that names its network interfaces
  // explicitly (NetworkInterface), and every <Domain> must carry Id="any" or a
  // number. Cyclone silently falls back to its defaults -- which pick the
  // external interface and multicast -- when a file has no element for the
  // domain id in use; problemFor() catches that before the domain exists.
  static BusConfiguration fromFile(const std::filesystem::path& path);

  // Diagnostics: Cyclone writes its effective configuration and the interfaces
  // it selected (categories "config,info") to `path`. The path may not contain
  // characters that would need escaping in XML or a comma (Cyclone's list separator).
  BusConfiguration withTraceFile(const std::filesystem::path& path) const;

  // Why this configuration may not be used for `domain_id`, or nothing when it may.
  std::optional<std::string> problemFor(std::uint32_t domain_id) const;

  // The text handed to dds_create_domain (the XML, plus the tracing fragment if any).
  std::string domainConfigurationText() const;

  const std::string& xml() const { return xml_; }
  // "embedded loopback configuration" or the file's path, for messages.
  const std::string& source() const { return source_; }
  bool isEmbeddedLoopback() const { return embedded_loopback_; }

 private:
  BusConfiguration(std::string xml, std::string source, bool embedded_loopback);

  std::string xml_;
  std::string source_;
  bool embedded_loopback_ = false;
  std::string trace_fragment_;
};

}  // namespace bondline::bus
