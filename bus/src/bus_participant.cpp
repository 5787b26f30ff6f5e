#include "bondline/bus/bus_participant.hpp"

#include <string>
#include <utility>

#include "bondline/bus/bus_error.hpp"
#include "dds_call.hpp"

namespace bondline::bus {

BusDomain::BusDomain(std::uint32_t domain_id, const BusConfiguration& configuration)
    : domain_id_(domain_id), configuration_(configuration) {
  if (domain_id > kMaxDomainId) {
    throw BusError("BusDomain", 0,
                   "domain id " + std::to_string(domain_id) + " is above " + std::to_string(kMaxDomainId));
  }
  if (const auto problem = configuration.problemFor(domain_id)) throw BusError("BusDomain", 0, *problem);
  // The domain must exist before any participant in it: a participant created
  // first would bring up an implicit domain configured from CYCLONEDDS_URI or
  // Cyclone's defaults. This explicit text is all Cyclone reads for it.
  const std::string text = configuration.domainConfigurationText();
  const dds_entity_t domain = detail::checkEntity(
      dds_create_domain(domain_id, text.c_str()), "dds_create_domain",
      "domain " + std::to_string(domain_id) + " with the " + configuration.source() +
          " (a second BusDomain for the same id in one process is refused)");
  domain_ = std::make_shared<detail::EntityNode>(domain, nullptr);
}

BusDomain::~BusDomain() = default;
BusDomain::BusDomain(BusDomain&&) noexcept = default;
BusDomain& BusDomain::operator=(BusDomain&&) noexcept = default;

BusParticipant::BusParticipant(const BusDomain& domain, const ParticipantOptions& options)
    : domain_id_(domain.id()), name_(options.name) {
  // Held before dds_create_participant: were the domain gone, Cyclone would
  // create an implicit one with its own configuration.
  std::shared_ptr<detail::EntityNode> domain_node = domain.domain_;
  if (!domain_node) throw BusError("BusParticipant", 0, "the domain was moved from");
  detail::QosPointer qos(dds_create_qos());
  if (!name_.empty()) dds_qset_entity_name(qos.get(), name_.c_str());
  const dds_entity_t participant = detail::checkEntity(
      dds_create_participant(domain_id_, qos.get(), nullptr), "dds_create_participant",
      "domain " + std::to_string(domain_id_) + (name_.empty() ? std::string() : " as '" + name_ + "'"));
  participant_ = std::make_shared<detail::EntityNode>(participant, std::move(domain_node));
}

BusParticipant::~BusParticipant() = default;
BusParticipant::BusParticipant(BusParticipant&&) noexcept = default;
BusParticipant& BusParticipant::operator=(BusParticipant&&) noexcept = default;

}  // namespace bondline::bus
