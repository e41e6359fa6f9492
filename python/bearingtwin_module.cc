// _bearingtwin: the C++ half of the Python module `bearingtwin` (docs/python.md). Each function
// calls the library function its CLI calls, so Python and CLI results are the same numbers;
// python/bearingtwin/__init__.py adds the Python-side signatures, file checks and docstrings.
//
// Arrays: inputs are read in place when they are C-contiguous float64 (else converted once);
// outputs hand the library's std::vector to numpy without a copy (the vector is moved into a
// capsule that numpy frees with the array).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/calibration_json.h"
#include "calibrate/jobs.h"
#include "calibrate/size.h"
#include "common/data_root.h"
#include "common/error.h"
#include "common/provenance.h"
#include "ingest/catalog.h"
#include "ingest/read_recording.h"
#include "signal/envelope.h"
#include "signal/fault_frequencies.h"
#include "signal/feature_json.h"
#include "signal/features.h"
#include "signal/kurtogram.h"
#include "signal/time_stats.h"
#include "twin/simulate_command.h"
#include "twin/twin_parameters_json.h"
#include "update/job.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::span<const double> AsSpan(const InArray& x) {
  if (x.ndim() != 1)
    throw bt::DataError("x must be a 1-D array, got " + std::to_string(x.ndim()) + " dimensions");
  return {x.data(), static_cast<std::size_t>(x.size())};
}

// Moves `v` into a numpy array that owns it.
py::array_t<double> ToNumpy(std::vector<double>&& v) {
  auto* owned = new std::vector<double>(std::move(v));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(),
                             free_when_done);
}

py::dict RecordingToDict(bt::ingest::Recording&& rec) {
  py::dict channels, units;
  for (auto& ch : rec.channels) {
    units[py::str(ch.name)] = ch.unit;
    channels[py::str(ch.name)] = ToNumpy(std::move(ch.samples));
  }
  py::dict d;
  d["channels"] = channels;
  d["units"] = units;
  d["sample_rate_hz"] = rec.sample_rate_hz;
  d["time_s"] = rec.time_s;
  d["shaft_speed_hz"] = rec.condition.shaft_speed_hz;
  d["radial_load_n"] = rec.condition.radial_load_n;
  d["bearing"] = rec.bearing.id;
  d["fault"] = bt::ingest::FaultTypeName(rec.fault);
  d["source_file"] = rec.source_file;
  d["warnings"] = rec.warnings;
  return d;
}

bt::ingest::Format FormatOrGuess(const std::string& format, const fs::path& path) {
  return format.empty() ? bt::ingest::GuessFormat(path) : bt::ingest::ParseFormat(format);
}

py::dict Read(const fs::path& path, const std::string& format, const std::string& channel,
              double sample_rate_hz, std::size_t max_rows) {
  bt::ingest::ReadOptions ro;
  ro.channel = channel;
  ro.sample_rate_hz = sample_rate_hz;
  ro.max_rows = max_rows;
  bt::ingest::Recording rec = bt::ingest::ReadRecording(path, FormatOrGuess(format, path), ro);
  return RecordingToDict(std::move(rec));
}

bool IsRunDataset(const std::string& d) { return d == "xjtu" || d == "femto" || d == "ims"; }

// What read_dataset iterates: the catalog entry and its snapshot files, in time order.
py::dict ResolveDataset(const std::string& name, const std::string& id,
                        const std::optional<fs::path>& data_root) {
  const auto root = bt::ResolveDataRoot(data_root);
  if (!root)
    throw bt::DataError("no data root: " + bt::DataRootHelp() + "\n" +
                        bt::ingest::MissingDataHelp(name));
  py::dict d;
  py::list snapshots;
  if (IsRunDataset(name)) {
    const bt::ingest::RunSpec run = bt::ingest::ResolveRun(name, id, *root);
    bt::ingest::RequireRunData(run);
    for (const auto& ref : bt::ingest::MakeReader(run.format)->ListRun(run.folder))
      snapshots.append(py::make_tuple(ref.path, ref.time_s));
    d["format"] = bt::ingest::FormatName(run.format);
    d["sample_rate_hz"] = run.sample_rate_hz;
    d["bearing"] = run.bearing.id;
    d["shaft_speed_hz"] = run.condition.shaft_speed_hz;
    d["radial_load_n"] = run.condition.radial_load_n;
    d["fault"] = bt::ingest::FaultTypeName(run.failed_element);
  } else {
    const bt::ingest::RecordSpec spec = bt::ingest::ResolveRecord(name, id, *root);
    bt::ingest::RequireRecordData(spec);
    snapshots.append(py::make_tuple(spec.file, 0.0));
    d["format"] = bt::ingest::FormatName(spec.format);
    d["sample_rate_hz"] = spec.sample_rate_hz;
    d["bearing"] = spec.bearing.id;
    d["shaft_speed_hz"] = spec.condition.shaft_speed_hz;
    d["radial_load_n"] = spec.condition.radial_load_n;
    d["fault"] = bt::ingest::FaultTypeName(spec.fault);
  }
  d["snapshots"] = snapshots;
  return d;
}

py::dict FaultFrequencies(const std::string& bearing, double rpm) {
  const bt::signal::FaultFrequencies f =
      bt::signal::ComputeFaultFrequencies(bt::ingest::CatalogBearing(bearing), rpm / 60.0);
  py::dict d;
  d["shaft_speed_hz"] = f.shaft_speed_hz;
  d["ftf"] = f.ftf_hz;
  d["bpfo"] = f.bpfo_hz;
  d["bpfi"] = f.bpfi_hz;
  d["bsf"] = f.bsf_spin_hz;
  d["bsf_2x"] = f.bsf_2x_hz;
  return d;
}

py::dict TimeStats(const InArray& x) {
  const bt::signal::TimeStats s = bt::signal::ComputeTimeStats(AsSpan(x));
  py::dict d;
  d["mean"] = s.mean;
  d["std_dev"] = s.std_dev;
  d["rms"] = s.rms;
  d["peak"] = s.peak;
  d["peak_to_peak"] = s.peak_to_peak;
  d["crest_factor"] = s.crest_factor;
  d["kurtosis"] = s.kurtosis;
  d["skewness"] = s.skewness;
  d["shape_factor"] = s.shape_factor;
  d["impulse_factor"] = s.impulse_factor;
  d["margin_factor"] = s.margin_factor;
  return d;
}

py::tuple EnvelopeSpectrum(const InArray& x, double fs_hz, double band_low_hz, double band_high_hz,
                           double max_frequency_hz, const std::string& window) {
  bt::signal::EnvelopeOptions o;
  o.band_low_hz = band_low_hz;
  o.band_high_hz = band_high_hz;
  o.max_frequency_hz = max_frequency_hz;
  if (window == "rectangular") {
    o.window = bt::signal::Window::kRectangular;
  } else if (window != "hann") {
    throw bt::ConfigError("window = '" + window + "'; must be hann or rectangular");
  }
  bt::signal::EnvelopeSpectrum s = bt::signal::ComputeEnvelopeSpectrum(AsSpan(x), fs_hz, o);
  py::dict info;
  info["band_low_hz"] = s.band_low_hz;
  info["band_high_hz"] = s.band_high_hz;
  info["band_from_kurtogram"] = s.band_from_kurtogram;
  info["band_kurtosis"] = s.band_kurtosis;
  info["band_level"] = s.band_level;
  info["resolution_hz"] = s.resolution_hz;
  return py::make_tuple(ToNumpy(std::move(s.frequency_hz)), ToNumpy(std::move(s.amplitude)), info);
}

py::dict Kurtogram(const InArray& x, double fs_hz, int max_level, double min_bandwidth_hz) {
  bt::signal::KurtogramOptions o;
  o.max_level = max_level;
  o.min_bandwidth_hz = min_bandwidth_hz;
  bt::signal::Kurtogram k = bt::signal::FastKurtogram(AsSpan(x), fs_hz, o);
  py::list rows;
  for (auto& r : k.rows) {
    py::dict row;
    row["level"] = r.level;
    row["bandwidth_hz"] = r.bandwidth_hz;
    row["kurtosis"] = ToNumpy(std::move(r.kurtosis));
    rows.append(row);
  }
  py::dict d;
  d["max_level"] = k.max_level;
  d["rows"] = rows;
  d["best_level"] = k.best_level;
  d["best_center_hz"] = k.best_center_hz;
  d["best_bandwidth_hz"] = k.best_bandwidth_hz;
  d["best_kurtosis"] = k.best_kurtosis;
  d["best_low_hz"] = k.best_low_hz();
  d["best_high_hz"] = k.best_high_hz();
  return d;
}

// The rows of ExtractFeatures with the default FeatureOptions, as the features CLI prints them
// (feature_json.h ToJson), one JSON object per channel.
std::string Features(const InArray& x, double fs_hz, const std::string& bearing,
                     double shaft_speed_hz, const std::string& channel, const std::string& source,
                     double time_s, double band_low_hz, double band_high_hz) {
  bt::ingest::Recording rec;
  rec.sample_rate_hz = fs_hz;
  rec.time_s = time_s;
  rec.source_file = source;
  const auto s = AsSpan(x);
  rec.channels.push_back({channel, "g", std::vector<double>(s.begin(), s.end())});
  if (!bearing.empty()) rec.bearing = bt::ingest::CatalogBearing(bearing);
  rec.condition.shaft_speed_hz = shaft_speed_hz;
  bt::signal::FeatureOptions options;
  options.envelope.band_low_hz = band_low_hz;
  options.envelope.band_high_hz = band_high_hz;
  options.Validate();
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : bt::signal::ExtractFeatures(rec, options))
    a.push_back(bt::signal::ToJson(r));
  return a.dump();
}

py::dict Simulate(bt::twin::SimulateCommand cmd, const std::string& integrator,
                  const std::string& command_line) {
  cmd.sim.integrator.kind = integrator == "reference" ? bt::twin::IntegratorKind::kReference
                                                      : bt::twin::IntegratorKind::kFast;
  if (integrator != "fast" && integrator != "reference")
    throw bt::ConfigError("integrator = '" + integrator + "'; must be fast or reference");
  bt::twin::SimulationResult result;
  bt::twin::TwinParameters params;
  if (!cmd.out_csv.empty()) {
    bt::Provenance prov;
    prov.command_line = command_line;
    params = bt::twin::ResolveParameters(cmd);
    result = bt::twin::RunSimulateCommand(cmd, prov);
  } else {
    // In memory: the same two calls as RunSimulateCommand, without the files. ResolveParameters
    // validates the whole command, output path included, so it is given a placeholder name.
    cmd.out_csv = "in_memory.csv";
    params = bt::twin::ResolveParameters(cmd);
    result = bt::twin::SimulateWithStats(params, cmd.sim);
  }
  py::dict d = RecordingToDict(std::move(result.recording));
  d["params_json"] = nlohmann::json(params).dump();
  d["internal_rate_hz"] = result.internal_rate_hz;
  d["seed"] = cmd.sim.seed;
  return d;
}

std::string Calibrate(bt::calibrate::CalibrateJob job, const std::string& law) {
  if (law == "gebraeel") {
    job.options.indicator_fit.law = bt::fit::DegradationLaw::kGebraeel;
    job.options.defect_fit.law = bt::fit::DegradationLaw::kGebraeel;
  } else if (law != "seed-exponential") {
    throw bt::ConfigError("law = '" + law + "'; must be seed-exponential or gebraeel");
  }
  bt::calibrate::RunCalibrateJob(job);
  // The file as written, so that the dict is exactly the CLI's JSON.
  std::ifstream in(job.out);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Size(bt::calibrate::SizeJob job) {
  job.print_summary = false;
  bt::calibrate::RunSizeJob(job);
  // The file as written, so that the dict is exactly the CLI's JSON.
  std::ifstream in(job.json_out);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string Update(const bt::update::UpdateJob& job) {
  return bt::update::RunUpdateJob(job).dump();
}

}  // namespace

PYBIND11_MODULE(_bearingtwin, m) {
  m.doc() = "C++ core of bearingtwin; use the `bearingtwin` package, not this module.";
  static py::exception<bt::SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const bt::SolverError& e) {
      solver_error(e.what());
    } catch (const bt::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const bt::DataError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const bt::ConfigError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("__version__") = bt::ToolVersion();
  m.attr("git_commit") = bt::GitCommit();

  py::class_<bt::twin::SimulateCommand>(m, "_SimulateCommand")
      .def(py::init<>())
      .def_readwrite("bearing", &bt::twin::SimulateCommand::bearing)
      .def_readwrite("params_path", &bt::twin::SimulateCommand::params_path)
      .def_readwrite("rpm", &bt::twin::SimulateCommand::rpm)
      .def_readwrite("load_n", &bt::twin::SimulateCommand::load_n)
      .def_readwrite("fault", &bt::twin::SimulateCommand::fault)
      .def_readwrite("defect_width_mm", &bt::twin::SimulateCommand::defect_width_mm)
      .def_readwrite("defect_depth_mm", &bt::twin::SimulateCommand::defect_depth_mm)
      .def_readwrite("ramp_s", &bt::twin::SimulateCommand::ramp_s)
      .def_readwrite("out_csv", &bt::twin::SimulateCommand::out_csv)
      .def_property(
          "duration_s", [](const bt::twin::SimulateCommand& c) { return c.sim.duration_s; },
          [](bt::twin::SimulateCommand& c, double v) { c.sim.duration_s = v; })
      .def_property(
          "fs_hz", [](const bt::twin::SimulateCommand& c) { return c.sim.fs_hz; },
          [](bt::twin::SimulateCommand& c, double v) { c.sim.fs_hz = v; })
      .def_property(
          "seed", [](const bt::twin::SimulateCommand& c) { return c.sim.seed; },
          [](bt::twin::SimulateCommand& c, std::uint64_t v) { c.sim.seed = v; })
      .def_property(
          "discard_s", [](const bt::twin::SimulateCommand& c) { return c.sim.discard_s; },
          [](bt::twin::SimulateCommand& c, double v) { c.sim.discard_s = v; });

  using bt::calibrate::CalibrateJob;
  py::class_<CalibrateJob>(m, "_CalibrateJob")
      .def(py::init<>())
      .def_readwrite("dataset", &CalibrateJob::dataset)
      .def_readwrite("run_id", &CalibrateJob::run_id)
      .def_readwrite("data_root", &CalibrateJob::data_root)
      .def_readwrite("folder", &CalibrateJob::folder)
      .def_readwrite("format", &CalibrateJob::format)
      .def_readwrite("bearing", &CalibrateJob::bearing)
      .def_readwrite("rpm", &CalibrateJob::rpm)
      .def_readwrite("load_n", &CalibrateJob::load_n)
      .def_readwrite("fault", &CalibrateJob::fault)
      .def_readwrite("out", &CalibrateJob::out)
      .def_readwrite("report_dir", &CalibrateJob::report_dir)
      .def_readwrite("quiet", &CalibrateJob::quiet)
      .def_readwrite("synthetic_if_missing", &CalibrateJob::synthetic_if_missing)
      .def_readwrite("synthetic_snapshot_length", &CalibrateJob::synthetic_snapshot_length)
      .def_readwrite("seed", &CalibrateJob::seed)
      .def_readwrite("command_line", &CalibrateJob::command_line)
      .def_property(
          "channel", [](const CalibrateJob& j) { return j.options.channel; },
          [](CalibrateJob& j, const std::string& v) { j.options.channel = v; })
      .def_property(
          "max_rows", [](const CalibrateJob& j) { return j.options.trend.max_rows; },
          [](CalibrateJob& j, std::size_t v) { j.options.trend.max_rows = v; })
      .def_property(
          "max_snapshots", [](const CalibrateJob& j) { return j.options.trend.max_snapshots; },
          [](CalibrateJob& j, std::size_t v) { j.options.trend.max_snapshots = v; });

  using bt::update::UpdateJob;
  py::class_<UpdateJob>(m, "_UpdateJob")
      .def(py::init<>())
      .def_readwrite("file", &UpdateJob::file)
      .def_readwrite("format", &UpdateJob::format)
      .def_readwrite("bearing", &UpdateJob::bearing)
      .def_readwrite("rpm", &UpdateJob::rpm)
      .def_readwrite("load_n", &UpdateJob::load_n)
      .def_readwrite("fault", &UpdateJob::fault)
      .def_readwrite("holdout_files", &UpdateJob::holdout_files)
      .def_readwrite("holdout_rpm", &UpdateJob::holdout_rpm)
      .def_readwrite("dataset", &UpdateJob::dataset)
      .def_readwrite("record_id", &UpdateJob::record_id)
      .def_readwrite("holdout_records", &UpdateJob::holdout_records)
      .def_readwrite("data_root", &UpdateJob::data_root)
      .def_readwrite("channel", &UpdateJob::channel)
      .def_readwrite("resonator_hz", &UpdateJob::resonator_hz)
      .def_readwrite("json_out", &UpdateJob::json_out)
      .def_readwrite("report_dir", &UpdateJob::report_dir)
      .def_readwrite("quiet", &UpdateJob::quiet)
      .def_readwrite("command_line", &UpdateJob::command_line)
      .def_property(
          "seed", [](const UpdateJob& j) { return j.options.seed; },
          [](UpdateJob& j, std::uint64_t v) { j.options.seed = v; })
      .def_property(
          "twin_seconds", [](const UpdateJob& j) { return j.options.twin_duration_s; },
          [](UpdateJob& j, double v) { j.options.twin_duration_s = v; })
      .def_property(
          "max_steps", [](const UpdateJob& j) { return j.options.max_steps; },
          [](UpdateJob& j, int v) { j.options.max_steps = v; })
      .def_property(
          "twin_replicates", [](const UpdateJob& j) { return j.options.twin_replicates; },
          [](UpdateJob& j, int v) { j.options.twin_replicates = v; })
      .def_property(
          "bootstrap", [](const UpdateJob& j) { return j.options.bootstrap_replicates; },
          [](UpdateJob& j, int v) { j.options.bootstrap_replicates = v; });

  // The GIL is released around the long computations, so Python threads can run meanwhile.
  const auto nogil = py::call_guard<py::gil_scoped_release>();
  m.def("_read", &Read);
  m.def("_resolve_dataset", &ResolveDataset);
  m.def("_fault_frequencies", &FaultFrequencies);
  m.def("_time_stats", &TimeStats);
  m.def("_envelope_spectrum", &EnvelopeSpectrum);
  m.def("_kurtogram", &Kurtogram);
  m.def("_features", &Features);
  m.def("_simulate", &Simulate);
  m.def("_calibrate", &Calibrate, nogil);
  m.def("_update", &Update, nogil);
  using bt::calibrate::SizeJob;
  py::class_<SizeJob>(m, "_SizeJob")
      .def(py::init<>())
      .def_readwrite("dataset", &SizeJob::dataset)
      .def_readwrite("record_id", &SizeJob::record_id)
      .def_readwrite("data_root", &SizeJob::data_root)
      .def_readwrite("file", &SizeJob::file)
      .def_readwrite("format", &SizeJob::format)
      .def_readwrite("bearing", &SizeJob::bearing)
      .def_readwrite("rpm", &SizeJob::rpm)
      .def_readwrite("load_n", &SizeJob::load_n)
      .def_readwrite("fault", &SizeJob::fault)
      .def_readwrite("channel", &SizeJob::channel)
      .def_readwrite("json_out", &SizeJob::json_out)
      .def_readwrite("report_dir", &SizeJob::report_dir)
      .def_readwrite("quiet", &SizeJob::quiet)
      .def_readwrite("command_line", &SizeJob::command_line)
      .def_property(
          "seed", [](const SizeJob& j) { return j.options.seed; },
          [](SizeJob& j, std::uint64_t v) { j.options.seed = v; });
  m.def("_size", &Size, nogil);
}
