#include "common/data_root.h"

#include <cstdlib>

#ifndef BT_SOURCE_DIR_DEFINE
#define BT_SOURCE_DIR_DEFINE ""
#endif

namespace bt {

std::optional<std::filesystem::path> ResolveDataRoot(
    const std::optional<std::filesystem::path>& explicit_root) {
  namespace fs = std::filesystem;
  if (explicit_root) return *explicit_root;
  std::error_code ec;
  const fs::path cwd_default = fs::path("..") / "shared" / "datasets";
  if (fs::is_directory(cwd_default, ec)) return fs::weakly_canonical(cwd_default, ec);
  const std::string source_dir = BT_SOURCE_DIR_DEFINE;
  if (!source_dir.empty()) {
    const fs::path beside = fs::path(source_dir).parent_path() / "shared" / "datasets";
    if (fs::is_directory(beside, ec)) return beside;
  }
  if (const char* env = std::getenv("BEARINGTWIN_DATA"); env && *env) return fs::path(env);
  return std::nullopt;
}

std::string DataRootHelp() {
  return "The data root is --data-root DIR if given, else ../shared/datasets if that folder "
         "exists, else $BEARINGTWIN_DATA. See docs/data.md for the expected layout.";
}

}  // namespace bt
