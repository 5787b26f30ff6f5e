#pragma once
// The one place a test writes files: a fresh, empty directory of its own,
//   <temp dir>/bondline-<Suite.Test>[-<label>]-<pid>-<n>
// (std::filesystem::temp_directory_path(), so TMPDIR is honoured; the running
// test's name, this process's id and a per-process counter, so concurrent
// tests, ctest -j runs and other worktrees on the machine never share one).
// It is removed with everything in it on destruction, unless the environment
// has BONDLINE_KEEP_SCRATCH=1: then it is kept and its path printed on stderr.
#include <filesystem>
#include <string>

namespace bondline::testing {

class ScratchDirectory {
 public:
  // `label` tells several directories of one test apart (and names the
  // directory when no test is running).
  explicit ScratchDirectory(const std::string& label = {});
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  const std::filesystem::path& directory() const { return directory_; }
  std::string string() const { return directory_.string(); }
  // directory() / file, as a string.
  std::string path(const std::string& file) const { return (directory_ / file).string(); }
  std::filesystem::path operator/(const std::filesystem::path& relative) const { return directory_ / relative; }

 private:
  std::filesystem::path directory_;
};

// True when BONDLINE_KEEP_SCRATCH=1: scratch directories are kept for debugging.
bool keepScratch();

}  // namespace bondline::testing
