// The per-format readers behind MakeReader, and the helpers they share.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ingest/read_recording.h"

namespace bt::ingest::internal {

std::unique_ptr<Reader> MakeXjtuReader();
std::unique_ptr<Reader> MakeFemtoReader();
std::unique_ptr<Reader> MakeImsReader();
std::unique_ptr<Reader> MakeCwruReader();
std::unique_ptr<Reader> MakePaderbornReader();

/// The trailing decimal number of a file stem: "105" -> 105, "12k_DE_IR007_0_105" -> 105.
std::optional<long> TrailingNumber(const std::string& stem);
/// The whole stem as a number if it is all digits: "05" -> 5, "a5" -> nullopt.
std::optional<long> WholeNumber(const std::string& stem);

/// Keeps only the channel `name` (all when empty). DataError naming `file` and the channels.
void SelectChannel(Recording* recording, const std::string& name);

/// Byte limit for a text file allowed to hold `max_rows` rows.
std::size_t MaxTextBytes(std::size_t max_rows);

/// Files of `dir` whose name gives a snapshot number through `number_of` (nullopt = not a
/// snapshot), sorted by number. DataError naming the folder if it is missing or has none, and
/// naming both files if two give the same number.
std::vector<SnapshotRef> ListNumberedSnapshots(
    const std::filesystem::path& dir, const std::string& pattern_text,
    const std::function<std::optional<long>(const std::filesystem::path&)>& number_of);

}  // namespace bt::ingest::internal
