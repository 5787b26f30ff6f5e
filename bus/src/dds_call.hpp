#pragma once
// Private: the one place DDS return codes become BusError, and the owning
// handle that keeps a DDS entity and its parents alive.
#include <dds/dds.h>

#include <memory>
#include <string>
#include <utility>

namespace bondline::bus::detail {

// Throws BusError naming `call` when `result` is a DDS error; returns it otherwise.
dds_entity_t checkEntity(dds_entity_t result, const char* call, const std::string& detail = {});
void checkReturn(dds_return_t result, const char* call, const std::string& detail = {});

// A DDS entity deleted when the last owner lets go. Holding the parent keeps
// the participant alive while a writer lives, and the domain while a
// participant lives, so the public classes may be destroyed in any order.
struct EntityNode {
  EntityNode(dds_entity_t entity_handle, std::shared_ptr<EntityNode> parent_node)
      : entity(entity_handle), parent(std::move(parent_node)) {}
  ~EntityNode();
  EntityNode(const EntityNode&) = delete;
  EntityNode& operator=(const EntityNode&) = delete;

  dds_entity_t entity;
  std::shared_ptr<EntityNode> parent;
};

// Deleter for the QoS objects dds_create_qos returns.
struct QosDeleter {
  void operator()(dds_qos_t* qos) const { dds_delete_qos(qos); }
};
using QosPointer = std::unique_ptr<dds_qos_t, QosDeleter>;

}  // namespace bondline::bus::detail
