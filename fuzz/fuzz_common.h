// Shared pieces of the libFuzzer targets (docs/reliability.md).
//
// Every target feeds the fuzz input to one entry point that reads outside data. A bt::Error is
// the normal "rejected" outcome; any other exception is reported and aborts, so libFuzzer
// records it as a crash together with the input. Crashes, sanitizer reports and leaks are
// caught by libFuzzer and the sanitizers themselves.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "common/error.h"

namespace bt::fuzz {

/// A per-process scratch folder on tmpfs when available (/dev/shm), else the temp folder.
/// The readers under test take file names, so the input goes through a real file.
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    std::error_code ec;
    std::filesystem::path base = "/dev/shm";
    if (const char* env = std::getenv("BT_FUZZ_TMP")) base = env;
    if (!std::filesystem::is_directory(base, ec) || ::access(base.c_str(), W_OK) != 0)
      base = std::filesystem::temp_directory_path();
    auto d = base / ("bt_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    // Removed when the fuzzer exits normally; a crash leaves it for inspection.
    std::atexit([] {
      std::error_code e;
      std::filesystem::remove_all(ScratchDir(), e);
    });
    return d;
  }();
  return dir;
}

/// Writes the fuzz input to ScratchDir()/relative (creating folders) and returns the path.
inline std::filesystem::path WriteInput(const std::string& relative, const uint8_t* data,
                                        size_t size) {
  const auto path = ScratchDir() / relative;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write scratch file %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Runs `body`; a bt::Error is a rejection, anything else a finding (abort with the type).
template <typename F>
void Guarded(const char* what, F&& body) {
  try {
    body();
  } catch (const bt::Error&) {
    // Rejected with a documented error: the expected outcome for bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz finding in %s: unexpected %s: %s\n", what, typeid(e).name(),
                 e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz finding in %s: unexpected non-std exception\n", what);
    std::abort();
  }
}

/// Aborts with a message when an invariant of an accepted input does not hold.
inline void Check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz finding: %s\n", what);
    std::abort();
  }
}

}  // namespace bt::fuzz
