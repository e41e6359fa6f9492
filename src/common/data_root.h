// Where the measured datasets live (docs/data.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace bt {

/// Resolves the data root, in this order:
///  1. `explicit_root`, when given (the CLIs' --data-root);
///  2. `../shared/datasets` relative to the current folder, when it exists;
///  3. `../shared/datasets` beside the source checkout this binary was built from, when it exists;
///  4. the environment variable BEARINGTWIN_DATA, when set.
/// Returns nullopt when none applies; callers then say what is missing and where to get it.
std::optional<std::filesystem::path> ResolveDataRoot(
    const std::optional<std::filesystem::path>& explicit_root = std::nullopt);

/// A one-paragraph explanation of how the data root is chosen, for error messages.
std::string DataRootHelp();

}  // namespace bt
