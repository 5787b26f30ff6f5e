#pragma once
// A domain id of this process's own. Runs that carry their whole system in one
// process (`bondline run`, tests) must not hear each other: two of them in one
// domain would mix their vehicles' samples. Each takes an exclusive lock on one
// id of a range (a file in /tmp) for as long as the claim lives.
#include <cstdint>
#include <optional>

namespace bondline::bus {

class DomainClaim {
 public:
  // The first free id of [first, first + count), starting at an offset derived
  // from the process id; nothing when every id is taken.
  static std::optional<DomainClaim> claim(std::uint32_t first, std::uint32_t count);
  ~DomainClaim();
  DomainClaim(DomainClaim&& other) noexcept;
  DomainClaim& operator=(DomainClaim&& other) noexcept;
  DomainClaim(const DomainClaim&) = delete;
  DomainClaim& operator=(const DomainClaim&) = delete;

  std::uint32_t id() const { return id_; }

 private:
  DomainClaim(std::uint32_t id, int descriptor) : id_(id), descriptor_(descriptor) {}
  std::uint32_t id_ = 0;
  int descriptor_ = -1;
};

// Where `bondline run` looks for a private id (tests use the same range).
inline constexpr std::uint32_t kPrivateDomainFirst = 100;
inline constexpr std::uint32_t kPrivateDomainCount = 130;

}  // namespace bondline::bus
