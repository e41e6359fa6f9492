// The update report: JSON (one entry per step, provenance), a Markdown table, SVG plots.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "common/provenance.h"
#include "update/update.h"

namespace bt::update {

/// {"schema_version": 1, "provenance": {...}, "holdout": "...", "initial": {fit, holdout},
///  "steps": [{"effect", "accepted", "params": [{name, unit, value, lower95, upper95,
///  identifiable}], "error_before": {"fit": Metrics, "holdout": Metrics}, "error_after": ...,
///  "ranking": [...], "confused_with": [...], "note"}], "final": {...}, "verdict", "notes"}.
/// Metrics objects: fault_frequency_error_pct, combined, envelope, raw_lines,
/// spectral_distance, resonance, rms_error_pct, kurtosis_error_pct, crest_error_pct, aic,
/// num_terms. NaN is written as null.
nlohmann::json ToJson(const UpdateResult& result, const Provenance& provenance);

/// One Markdown table: one row per step with the fault-frequency error and combined residual
/// before and after on fit and held-out data, then the verdict.
std::string MarkdownTable(const UpdateResult& result);

/// Writes envelope_before.svg and envelope_after.svg (measured vs twin SES), report.md and
/// report.html (common/html_report.h) into `dir` (atomically, creating it).
void WriteReportDir(const UpdateResult& result, const std::filesystem::path& dir);

}  // namespace bt::update
