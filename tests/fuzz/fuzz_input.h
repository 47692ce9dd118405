// Shared by the harnesses: the readers under test take file paths, so each input is written
// to a scratch file of this process first; the readers' contract is that bad input throws
// std::invalid_argument (InputError) and nothing else, so any other exception escapes the
// harness and libFuzzer reports it as a finding, like a crash, a leak or undefined behaviour.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace twoview::fuzz {

inline const std::string& ScratchFolder() {
  static const std::string dir = [] {
    const std::string d = "/tmp/twoview_fuzz_" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Writes `bytes` to <scratch>/<name> and returns the path.
inline std::string WriteInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = ScratchFolder() + "/" + name;
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

inline std::string Text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Runs f and swallows the input errors of the contract.
template <typename F>
void ExpectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace twoview::fuzz
