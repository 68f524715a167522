// Shared by the libFuzzer harnesses: the readers under test take paths, so each input is written
// to a file in a folder of this process's own (made once, removed at exit).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace trailscope::fuzz {

// The process's scratch folder under $TMPDIR (or /tmp).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/trailscope_fuzz_XXXXXX";
    if (!mkdtemp(pattern.data())) std::abort();
    static const std::string keep = pattern;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return std::filesystem::path(pattern);
  }();
  return dir;
}

// Writes `size` bytes to `name` in the scratch folder (replacing it) and returns the path.
inline std::string WriteFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path p = ScratchDir() / name;
  FILE* f = std::fopen(p.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
    std::abort();
  return p.string();
}

// Splits the input at NUL bytes into at most `n` parts (the last part keeps any further NULs).
inline std::vector<std::string> SplitAtNul(const uint8_t* data, size_t size, size_t n) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0 && parts.size() < n)
      parts.emplace_back();
    else
      parts.back().push_back(static_cast<char>(data[i]));
  }
  return parts;
}

// Stops the fuzzer with a finding (an outcome a reader must never produce).
[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

}  // namespace trailscope::fuzz
