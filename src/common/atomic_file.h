// Crash-safe output: every file a CLI writes goes through here.
//
// The content is written to a temporary file in the destination folder, flushed with fsync,
// and renamed over the final name. A reader therefore sees either the old file, or the whole
// new one, never a partial file, even if the process is killed mid-write.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace bt {

/// Writes `content` to `path` atomically. Creates missing parent folders.
/// Throws IoError naming the path on failure; no partial file is left behind.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

/// Streams into a temporary file via `writer`, then renames it to `path`. If `writer` throws,
/// the temporary file is removed and the exception propagates.
void WriteFileAtomic(const std::filesystem::path& path,
                     const std::function<void(std::ostream&)>& writer);

/// Renames a finished temporary file `tmp` over `path` after fsync. Used by writers that go
/// through a C library (matio) that needs a file name.
void CommitTempFile(const std::filesystem::path& tmp, const std::filesystem::path& path);

/// A unique temporary name beside `path` (same folder, so that rename is atomic).
std::filesystem::path TempPathFor(const std::filesystem::path& path);

}  // namespace bt
