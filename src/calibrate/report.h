// Human-readable reports: Markdown with SVG plots, written atomically into a folder.
#pragma once

#include <filesystem>

#include "calibrate/calibrate.h"
#include "calibrate/generate.h"
#include "common/provenance.h"

namespace bt::calibrate {

/// report.md plus trends.svg, indicator_law.svg, defect.svg and snapshots.svg (measured and
/// twin waveforms early and late in the life; the measured ones are re-read from the run), and
/// report.html, the same as one self-contained page (common/html_report.h).
void WriteCalibrationReport(const Calibration& c, const std::filesystem::path& dir);

/// generate_report.json and generate_report.md (+ SVGs) comparing twin and measured trends.
void WriteGenerateReport(const Calibration& c, const TrendComparison& cmp, const Provenance& prov,
                         const std::filesystem::path& dir);

}  // namespace bt::calibrate
