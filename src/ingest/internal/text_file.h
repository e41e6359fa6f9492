// Whole-file reads for the text formats: one read into a buffer, then the encoding checks that
// every CSV-like format shares (empty file, UTF-8 BOM, UTF-16, binary).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace bt::ingest::internal {

/// The file's bytes. DataError naming the file if it cannot be read, is empty, is larger than
/// `max_bytes`, is UTF-16/UTF-32 or holds NUL bytes.
std::string ReadTextFile(const std::filesystem::path& file, std::size_t max_bytes);

/// The first line of the file (without the line ending and a UTF-8 BOM), reading only as much
/// as needed. DataError as ReadTextFile.
std::string ReadFirstLine(const std::filesystem::path& file);

/// `text` without a leading UTF-8 byte-order mark.
std::string_view StripBom(std::string_view text);

}  // namespace bt::ingest::internal
