#include "bondline/bus/domain_claim.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <string>
#include <utility>

namespace bondline::bus {

std::optional<DomainClaim> DomainClaim::claim(std::uint32_t first, std::uint32_t count) {
  if (count == 0) return std::nullopt;
  const auto start = static_cast<std::uint32_t>(getpid()) % count;
  for (std::uint32_t offset = 0; offset < count; ++offset) {
    const std::uint32_t candidate = first + (start + offset) % count;
    const std::string path = "/tmp/bondline-dds-domain-" + std::to_string(candidate) + ".lock";
    const int descriptor = open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (descriptor < 0) continue;
    if (flock(descriptor, LOCK_EX | LOCK_NB) == 0) return DomainClaim(candidate, descriptor);
    close(descriptor);
  }
  return std::nullopt;
}

DomainClaim::~DomainClaim() {
  if (descriptor_ >= 0) close(descriptor_);  // releases the lock
}

DomainClaim::DomainClaim(DomainClaim&& other) noexcept
    : id_(other.id_), descriptor_(std::exchange(other.descriptor_, -1)) {}

DomainClaim& DomainClaim::operator=(DomainClaim&& other) noexcept {
  if (this != &other) {
    if (descriptor_ >= 0) close(descriptor_);
    id_ = other.id_;
    descriptor_ = std::exchange(other.descriptor_, -1);
  }
  return *this;
}

}  // namespace bondline::bus
