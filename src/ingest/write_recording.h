// Writing Recordings in the dataset formats, so that twin output can be fed to any tool that
// reads the real data, and so that readers can be tested on round trips.
#pragma once

#include <filesystem>

#include "ingest/read_recording.h"
#include "ingest/recording.h"

namespace bt::ingest {

/// Writes `recording` to `path` atomically (bt::WriteFileAtomic / CommitTempFile).
///  * kXjtu: header `Horizontal_vibration_signals,Vertical_vibration_signals`, then the channels
///    "horizontal" and "vertical".
///  * kFemto: 6 columns hour, minute, second, microsecond, horizontal, vertical; the clock
///    columns are Recording::time_s + i / sample_rate_hz, taken as seconds since midnight.
///  * kIms: tab-separated, 4 or 8 channels in the recording's order.
///  * kCwru: MATLAB v5 with `X<nnn>_DE_time` (and _FE_/_BA_) column vectors and `X<nnn>RPM`
///    (= 60 · shaft_speed_hz). nnn is the trailing number of the file stem ("105.mat" → X105),
///    or 000 when the stem has none. Channels must be named DE, FE or BA.
/// Numbers in text formats are written in the shortest form that reads back to the same
/// double (std::to_chars), so a round trip is exact.
/// Throws DataError if the recording does not fit the format (channels, rate), IoError if the
/// file cannot be written. kPaderborn is not supported (ConfigError).
void WriteRecording(const std::filesystem::path& path, const Recording& recording, Format format);

}  // namespace bt::ingest
