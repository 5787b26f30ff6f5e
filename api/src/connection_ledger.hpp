#pragma once
// Who holds the server's connections and event streams, per source address,
// so that no one client can take them all (http_server.hpp says the rules).
// Plain counters under a lock: the accept handler and every session's strand
// use it.
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

namespace bondline::api {

struct LedgerLimits {
  std::size_t max_connections = 256;
  std::size_t max_connections_per_client = 32;
  std::size_t reserved_connections = 16;
  std::size_t max_streams = 128;
  std::size_t max_streams_per_client = 8;
};

enum class Admission {
  ordinary,  // a share of max_connections
  reserved,  // over a cap: health and the token holder only; an address holds at
             // most a quarter of the reserve (at least 1), so no one client takes it all
  refused,   // over the reserve too
};

class ConnectionLedger {
 public:
  explicit ConnectionLedger(LedgerLimits limits) : limits_(limits) {}

  [[nodiscard]] Admission admit(const std::string& client);
  void release(const std::string& client, Admission admission);
  // One more event stream for `client`; false (and nothing counted) over a cap.
  [[nodiscard]] bool openStream(const std::string& client);
  void closeStream(const std::string& client);

  std::size_t connectionsOf(const std::string& client) const;
  std::size_t streams() const;

 private:
  static void decrement(std::map<std::string, std::size_t>& counts, const std::string& client);

  LedgerLimits limits_;
  mutable std::mutex mutex_;
  std::size_t ordinary_ = 0;
  std::size_t reserved_ = 0;
  std::size_t streams_ = 0;
  std::map<std::string, std::size_t> connections_per_client_;  // ordinary ones
  std::map<std::string, std::size_t> reserved_per_client_;
  std::map<std::string, std::size_t> streams_per_client_;
};

}  // namespace bondline::api
