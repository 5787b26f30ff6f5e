#include "connection_ledger.hpp"

#include <algorithm>

namespace bondline::api {

Admission ConnectionLedger::admit(const std::string& client) {
  std::lock_guard lock(mutex_);
  std::size_t& held = connections_per_client_[client];
  if (ordinary_ < limits_.max_connections && held < limits_.max_connections_per_client) {
    ++ordinary_;
    ++held;
    return Admission::ordinary;
  }
  if (held == 0) connections_per_client_.erase(client);
  const std::size_t reserve_share = std::max<std::size_t>(1, limits_.reserved_connections / 4);
  const auto found = reserved_per_client_.find(client);
  const std::size_t reserved_held = found == reserved_per_client_.end() ? 0 : found->second;
  if (reserved_ < limits_.reserved_connections && reserved_held < reserve_share) {
    ++reserved_;
    ++reserved_per_client_[client];
    return Admission::reserved;
  }
  return Admission::refused;
}

void ConnectionLedger::release(const std::string& client, Admission admission) {
  std::lock_guard lock(mutex_);
  if (admission == Admission::ordinary) {
    --ordinary_;
    decrement(connections_per_client_, client);
  } else if (admission == Admission::reserved) {
    --reserved_;
    decrement(reserved_per_client_, client);
  }
}

bool ConnectionLedger::openStream(const std::string& client) {
  std::lock_guard lock(mutex_);
  const auto found = streams_per_client_.find(client);
  const std::size_t held = found == streams_per_client_.end() ? 0 : found->second;
  if (streams_ >= limits_.max_streams || held >= limits_.max_streams_per_client) return false;
  ++streams_;
  ++streams_per_client_[client];
  return true;
}

void ConnectionLedger::closeStream(const std::string& client) {
  std::lock_guard lock(mutex_);
  --streams_;
  decrement(streams_per_client_, client);
}

std::size_t ConnectionLedger::connectionsOf(const std::string& client) const {
  std::lock_guard lock(mutex_);
  const auto found = connections_per_client_.find(client);
  return found == connections_per_client_.end() ? 0 : found->second;
}

std::size_t ConnectionLedger::streams() const {
  std::lock_guard lock(mutex_);
  return streams_;
}

void ConnectionLedger::decrement(std::map<std::string, std::size_t>& counts, const std::string& client) {
  const auto found = counts.find(client);
  if (found == counts.end()) return;
  if (--found->second == 0) counts.erase(found);
}

}  // namespace bondline::api
