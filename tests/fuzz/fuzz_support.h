#pragma once
// Shared by the libFuzzer harnesses: every parser reads files, so each input is written to a
// scratch file first (in $TMPDIR, one folder per process), then read by the real reader. A
// reader may refuse an input only with gts::Error: any other exception, a crash, a leak or
// undefined behaviour (ASan, UBSan) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "gts/common/error.h"

namespace gts::fuzz {

inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const std::filesystem::path d = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
                                    ("gts_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes the input as `name` in the scratch folder and returns its path.
inline std::filesystem::path writeInput(const std::string& name, const std::uint8_t* data,
                                        std::size_t size) {
  const std::filesystem::path file = scratchDir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file;
}

// Runs `read`; gts::Error is the one accepted way to refuse an input.
template <typename F>
void refusedOnlyWithError(F&& read) {
  try {
    read();
  } catch (const gts::Error&) {
  }
}

}  // namespace gts::fuzz
