// The ingest side of the fuzz targets: read one scratch file in one format and check the
// documented properties of whatever the reader accepts.
#pragma once

#include <cmath>
#include <string>

#include "fuzz/fuzz_common.h"
#include "ingest/read_recording.h"

namespace bt::fuzz {

/// Properties every accepted Recording has (src/ingest/read_recording.h, docs/data.md):
/// at least one channel, all channels equally long and non-empty, finite samples, a positive
/// finite sample rate.
inline void CheckRecording(const bt::ingest::Recording& r) {
  Check(!r.channels.empty(), "accepted recording has no channels");
  Check(r.sample_rate_hz > 0 && std::isfinite(r.sample_rate_hz),
        "accepted recording has a bad sample rate");
  const std::size_t n = r.num_samples();
  Check(n > 0, "accepted recording has no samples");
  for (const auto& c : r.channels) {
    Check(c.samples.size() == n, "accepted recording has channels of different lengths");
    for (double x : c.samples)
      Check(std::isfinite(x), "accepted recording holds a NaN or Inf sample");
  }
}

/// Reads `file` as `format` through the public reader, checking the result.
inline void ReadAndCheck(const std::filesystem::path& file, bt::ingest::Format format) {
  Guarded("Reader::Read", [&] { CheckRecording(bt::ingest::ReadRecording(file, format)); });
}

}  // namespace bt::fuzz
