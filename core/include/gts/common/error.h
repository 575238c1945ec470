#pragma once
// The one exception type of the core. Its message always names the file (when there is one) and
// what is wrong with it, so a user can act on it without a debugger.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace gts {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  Error(const std::filesystem::path& file, const std::string& problem)
      : std::runtime_error(file.string() + ": " + problem), file_(file) {}

  // The file the error is about; empty when it is not about a file.
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
};

// Thrown when a long operation notices that its progress sink asked it to stop.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace gts
