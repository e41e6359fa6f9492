// Provenance recorded in every exported result: which code, which inputs, which command.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bt {

/// The tool version (from CMake's project version) and the git commit it was built from.
/// The commit ends in "-dirty" when the build tree had uncommitted changes.
std::string ToolVersion();
std::string GitCommit();

/// Hex SHA-256 of a file's bytes. Throws DataError naming the file if it cannot be read.
std::string Sha256File(const std::filesystem::path& path);
/// Hex SHA-256 of a byte string.
std::string Sha256Hex(const std::string& bytes);

struct InputChecksum {
  std::string path;  ///< As given, or relative to the data root.
  std::string sha256;
};

/// Everything needed to re-run and check an exported result.
struct Provenance {
  std::string tool = "bearingtwin";
  std::string version = ToolVersion();
  std::string git_commit = GitCommit();
  std::string command_line;
  std::optional<std::uint64_t> seed;
  std::vector<InputChecksum> inputs;
};

/// Joins argv into one shell-readable line (arguments with spaces are quoted).
std::string JoinCommandLine(int argc, const char* const* argv);
/// The same for a list of arguments.
std::string JoinArgs(const std::vector<std::string>& args);

}  // namespace bt
