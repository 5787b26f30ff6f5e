#pragma once
// A bus domain and the participants in it (RAII). A BusDomain creates the DDS
// domain with a pinned configuration (BusConfiguration, loopback by default)
// *before* any participant exists in it, which is the only way Cyclone does
// not fall back to its own configuration. Participants, writers and readers
// keep what they were made from alive: destruction order does not matter.
//
// One BusDomain per domain id per process (Cyclone refuses a second one); any
// number of participants in it -- `bondline run` puts the orchestrator and
// every agent in one process, each with its own participant.
//
// Threads: DDS is thread-safe, these objects are not -- use each domain,
// participant, writer, reader and monitor from one thread at a time.
#include <cstdint>
#include <memory>
#include <string>

#include "bondline/bus/bus_configuration.hpp"

namespace bondline::bus {

namespace detail {
struct EntityNode;  // a DDS entity handle plus what it depends on (bus/src)
}

// Cyclone's default port mapping (7400 + 250 * id + offsets) ends at 232.
inline constexpr std::uint32_t kMaxDomainId = 232;
// What the executables use unless told otherwise (not 0: ROS 2 and most DDS
// tools default to 0, and their traffic is none of ours). Tests use 100..229.
inline constexpr std::uint32_t kDefaultDomainId = 42;

class BusDomain {
 public:
  // Throws BusError when the configuration is unsafe for this id
  // (BusConfiguration::problemFor), the id is out of range, or
  // dds_create_domain fails (e.g. this process already created that domain).
  explicit BusDomain(std::uint32_t domain_id, const BusConfiguration& configuration = BusConfiguration::loopback());
  ~BusDomain();
  BusDomain(BusDomain&&) noexcept;
  BusDomain& operator=(BusDomain&&) noexcept;
  BusDomain(const BusDomain&) = delete;
  BusDomain& operator=(const BusDomain&) = delete;

  std::uint32_t id() const { return domain_id_; }
  const BusConfiguration& configuration() const { return configuration_; }

 private:
  friend class BusParticipant;
  std::uint32_t domain_id_;
  BusConfiguration configuration_;
  std::shared_ptr<detail::EntityNode> domain_;
};

struct ParticipantOptions {
  // Shown by DDS tools (the participant's entity name QoS); empty = none.
  std::string name;
};

class BusParticipant {
 public:
  explicit BusParticipant(const BusDomain& domain, const ParticipantOptions& options = {});
  ~BusParticipant();
  BusParticipant(BusParticipant&&) noexcept;
  BusParticipant& operator=(BusParticipant&&) noexcept;
  BusParticipant(const BusParticipant&) = delete;
  BusParticipant& operator=(const BusParticipant&) = delete;

  std::uint32_t domainId() const { return domain_id_; }
  const std::string& name() const { return name_; }

  // For bus/src only (writers and readers are created from it).
  const std::shared_ptr<detail::EntityNode>& node() const { return participant_; }

 private:
  std::uint32_t domain_id_;
  std::string name_;
  std::shared_ptr<detail::EntityNode> participant_;
};

}  // namespace bondline::bus
