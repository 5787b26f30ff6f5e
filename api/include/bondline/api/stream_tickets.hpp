#pragma once
// Short-lived, single-use tickets for the event streams under
// `serve --protect-reads`: a browser's EventSource cannot send an
// Authorization header, so the page asks for a ticket with its token
// (POST /v1/stream-tickets) and names it in the stream's URL (?ticket=). A
// ticket is 128 bits from the operating system's randomness, valid for
// `validity_s`, and opens one stream once. At most kMaxOutstanding are kept
// (the oldest is dropped first): a client asking for tickets it never uses
// cannot grow the server. Times are arguments (seconds on any steady clock).
#include <cstddef>
#include <deque>
#include <map>
#include <mutex>
#include <random>
#include <string>

namespace bondline::api {

class StreamTicketBook {
 public:
  static constexpr std::size_t kMaxOutstanding = 1024;

  explicit StreamTicketBook(double validity_s) : validity_s_(validity_s) {}

  std::string issue(double now_s);
  // Whether `ticket` would open a stream now (it is not used up).
  bool valid(const std::string& ticket, double now_s) const;
  // Uses the ticket up: true once, when it is valid.
  bool redeem(const std::string& ticket, double now_s);
  double validitySeconds() const { return validity_s_; }
  std::size_t outstanding() const;

 private:
  void dropExpired(double now_s);

  double validity_s_;
  mutable std::mutex mutex_;
  std::map<std::string, double> expires_at_;
  std::deque<std::string> issued_;  // oldest first
  std::random_device random_;
};

}  // namespace bondline::api
