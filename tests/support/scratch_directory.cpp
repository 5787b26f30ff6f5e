#include "support/scratch_directory.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <system_error>

namespace bondline::testing {
namespace {

// The running test's full name ("Suite.Test", parameterised "Prefix/Suite.Test/3"), or "".
std::string currentTestName() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info == nullptr) return {};
  return std::string(info->test_suite_name()) + "." + info->name();
}

// Letters, digits, '.', '-' and '_' only (the rest becomes '_'), at most `limit` characters.
std::string fileNamePart(std::string_view text, std::size_t limit) {
  std::string part;
  for (const char c : text.substr(0, limit)) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                       c == '-' || c == '_';
    part += plain ? c : '_';
  }
  return part;
}

}  // namespace

bool keepScratch() {
  const char* keep = std::getenv("BONDLINE_KEEP_SCRATCH");
  return keep != nullptr && std::string_view(keep) == "1";
}

ScratchDirectory::ScratchDirectory(const std::string& label) {
  static std::atomic<unsigned> sequence{0};
  // Appended piecewise: GCC 12 sees a -Wrestrict overlap in "literal" + std::string&&.
  std::string name = "bondline-";
  name += fileNamePart(currentTestName(), 120);
  if (!label.empty()) {
    if (name.back() != '-') name += '-';
    name += fileNamePart(label, 40);
  }
  if (name.back() == '-') name += "scratch";
  name += '-';
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(++sequence);
  directory_ = std::filesystem::temp_directory_path() / name;
  // Left over from an earlier process with this pid (kept, or killed before its clean-up).
  std::filesystem::remove_all(directory_);
  if (!std::filesystem::create_directory(directory_)) {
    throw std::runtime_error("cannot create scratch directory " + directory_.string());
  }
}

ScratchDirectory::~ScratchDirectory() {
  if (keepScratch()) {
    std::fprintf(stderr, "BONDLINE_KEEP_SCRATCH=1: kept %s\n", directory_.c_str());
    return;
  }
  std::error_code ignored;
  std::filesystem::remove_all(directory_, ignored);
}

}  // namespace bondline::testing
