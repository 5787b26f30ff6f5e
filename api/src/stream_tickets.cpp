#include "bondline/api/stream_tickets.hpp"

#include <cstdio>

namespace bondline::api {

std::string StreamTicketBook::issue(double now_s) {
  std::lock_guard lock(mutex_);
  dropExpired(now_s);
  std::string ticket;
  do {
    ticket.clear();
    for (int word = 0; word < 4; ++word) {
      char hex[9];
      std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(random_()));
      ticket += hex;
    }
  } while (expires_at_.count(ticket) != 0);
  while (issued_.size() >= kMaxOutstanding) {
    expires_at_.erase(issued_.front());
    issued_.pop_front();
  }
  expires_at_[ticket] = now_s + validity_s_;
  issued_.push_back(ticket);
  return ticket;
}

bool StreamTicketBook::valid(const std::string& ticket, double now_s) const {
  std::lock_guard lock(mutex_);
  const auto found = expires_at_.find(ticket);
  return found != expires_at_.end() && now_s <= found->second;
}

bool StreamTicketBook::redeem(const std::string& ticket, double now_s) {
  std::lock_guard lock(mutex_);
  const auto found = expires_at_.find(ticket);
  if (found == expires_at_.end()) return false;
  const bool in_time = now_s <= found->second;
  expires_at_.erase(found);  // used up, or too late: either way never again
  for (auto entry = issued_.begin(); entry != issued_.end(); ++entry) {
    if (*entry == ticket) {
      issued_.erase(entry);
      break;
    }
  }
  return in_time;
}

std::size_t StreamTicketBook::outstanding() const {
  std::lock_guard lock(mutex_);
  return expires_at_.size();
}

void StreamTicketBook::dropExpired(double now_s) {
  while (!issued_.empty()) {
    const auto found = expires_at_.find(issued_.front());
    if (found != expires_at_.end() && now_s <= found->second) break;
    if (found != expires_at_.end()) expires_at_.erase(found);
    issued_.pop_front();
  }
}

}  // namespace bondline::api
