"""bearingtwin: bearing condition monitoring and a physics digital twin, from Python.

The functions call the same C++ library functions as the command-line tools, so for the same
inputs and seed they return the same numbers (docs/python.md). Arrays are numpy float64; the
samples of a record are handed over from C++ without a copy.

Reading data
    read(path, format=None)                  one file -> Recording
    read_dataset(name, run, data_root=None)  the snapshots of a catalog run (or one record)
Signal processing (docs/signal.md)
    fault_frequencies(bearing, rpm)          kinematic fault lines FTF, BPFO, BPFI, BSF, 2xBSF
    time_stats(x)                            RMS, kurtosis, crest factor, ...
    envelope_spectrum(x, fs, band=None)      squared-envelope spectrum (fast-kurtogram band)
    kurtogram(x, fs, max_level=None)         Antoni's fast kurtogram
    features(x, fs, bearing=None, rpm=None)  the `features` CLI's row for one channel
The twin and its calibration (docs/model.md, docs/calibration.md, docs/update.md)
    simulate(bearing, rpm, load_n, ...)      5-DoF twin signals
    calibrate(dataset=..., run=..., ...)     the `calibrate` CLI; returns its JSON
    update(dataset=..., record=..., ...)     the `update` CLI; returns its JSON
    size(dataset=..., record=..., ...)       the `size` CLI; returns its JSON

Errors: ValueError for bad input (the message names the file, and the line or variable),
OSError for files that cannot be opened or written, SolverError when a fit or an integration
cannot give a usable answer.
"""

import json as _json
import os as _os
import errno as _errno
import shlex as _shlex
import tempfile as _tempfile
from dataclasses import dataclass as _dataclass, field as _field

from . import _bearingtwin as _core

__version__ = _core.__version__
git_commit = _core.git_commit

SolverError = _core.SolverError
SolverError.__doc__ = "A fit or an integration could not give a usable answer (CLI exit code 4)."

__all__ = [
    "Recording", "SolverError", "read", "read_dataset", "fault_frequencies", "time_stats",
    "envelope_spectrum", "kurtogram", "features", "simulate", "calibrate", "update", "size",
]


@_dataclass
class Recording:
    """One snapshot or record.

    channels: dict channel name -> numpy float64 array (e.g. "horizontal", "vertical"; CWRU
        "DE", "FE", "BA"); units: dict channel name -> unit ("g" for accelerations).
    sample_rate_hz, time_s (start within its run), shaft_speed_hz and radial_load_n (0 when
    unknown), bearing (catalog id, "" when unknown), fault ("outer", "inner", "ball", "none",
    "unknown", ...), source_file, warnings (non-fatal issues found while reading).
    """
    channels: dict
    units: dict
    sample_rate_hz: float
    time_s: float = 0.0
    shaft_speed_hz: float = 0.0
    radial_load_n: float = 0.0
    bearing: str = ""
    fault: str = "unknown"
    source_file: str = ""
    warnings: list = _field(default_factory=list)


def _require_file(path, what="file"):
    path = _os.fspath(path)
    if not _os.path.exists(path):
        raise FileNotFoundError(_errno.ENOENT, f"{what} not found", path)
    return path


def _set_given(job, **values):
    # Only the options given; the others keep the C++ job's defaults, which are the CLI's.
    for name, value in values.items():
        if value is not None:
            setattr(job, name, type(getattr(job, name))(value))


def _command_line(name, kwargs):
    # Provenance: a readable record of the call, in the CLI's spelling where one exists.
    args = " ".join(f"{k}={v!r}" for k, v in kwargs.items() if v is not None)
    return f"python: bearingtwin.{name}({args})"


def read(path, format=None, channel=None, sample_rate_hz=None, max_rows=50_000_000):
    """Read one measured file.

    path: the file. format: "xjtu", "femto", "cwru", "ims" or "paderborn" (default: guessed
    from the name and content). channel: read only this channel (default: all).
    sample_rate_hz: override the format's rate. max_rows: refuse larger files.
    Returns a Recording. FileNotFoundError if the file is absent; ValueError naming the file
    (and line, column or variable) if it cannot be parsed.
    """
    path = _require_file(path)
    d = _core._read(path, format or "", channel or "", float(sample_rate_hz or 0), int(max_rows))
    return Recording(**d)


def read_dataset(name, run, data_root=None):
    """Iterate the snapshots of a catalog run, in time order, one at a time.

    name: "xjtu", "femto", "ims" (run-to-failure runs) or "cwru", "paderborn" (one record,
    yielded once). run: the run or record id ("2_5", "1_2", "130"). data_root: the dataset
    root (default: ../shared/datasets if it exists, else $BEARINGTWIN_DATA; docs/data.md).
    Each Recording's time_s is relative to the first snapshot; the bearing, shaft speed and
    load come from the catalog when the file has none. ValueError naming what is missing and
    where to get it when the data are absent.
    """
    spec = _core._resolve_dataset(name, str(run),
                                  None if data_root is None else _os.fspath(data_root))
    for path, time_s in spec["snapshots"]:
        d = _core._read(path, spec["format"], "", float(spec["sample_rate_hz"]), 50_000_000)
        rec = Recording(**d)
        if name in ("xjtu", "femto", "ims"):
            rec.time_s = time_s
        if not rec.bearing:
            rec.bearing = spec["bearing"]
        if rec.shaft_speed_hz <= 0:
            rec.shaft_speed_hz = spec["shaft_speed_hz"]
        if rec.radial_load_n <= 0:
            rec.radial_load_n = spec["radial_load_n"]
        if rec.fault == "unknown":
            rec.fault = spec["fault"]
        yield rec


def fault_frequencies(bearing, rpm):
    """Kinematic fault frequencies in Hz of a catalog bearing at a shaft speed.

    bearing: catalog id ("6205", "6203", "uer204", ...). rpm: shaft speed [rpm].
    Returns {"shaft_speed_hz", "ftf", "bpfo", "bpfi", "bsf" (ball spin), "bsf_2x"} in Hz,
    the values of the `freqs` CLI. ValueError for an unknown bearing or rpm <= 0.
    """
    return _core._fault_frequencies(str(bearing), float(rpm))


def time_stats(x):
    """Time-domain statistics of one channel (population moments; Pearson kurtosis, 3 for a
    Gaussian): mean, std_dev, rms, peak, peak_to_peak, crest_factor, kurtosis, skewness,
    shape_factor, impulse_factor, margin_factor. ValueError for an empty or non-finite x."""
    return _core._time_stats(x)


def _band(band):
    if band is None:
        return 0.0, 0.0
    low, high = band
    return float(low), float(high)


def envelope_spectrum(x, fs, band=None, max_frequency_hz=0.0, window="hann", info=False):
    """Squared-envelope spectrum (SES) of x sampled at fs [Hz].

    band: (low_hz, high_hz) demodulation band; None = the fast kurtogram's best band wide
    enough for the SES. max_frequency_hz: keep only lines up to it (0 = all). window: "hann"
    or "rectangular". Returns (freq_hz, amplitude) numpy arrays; amplitude in (signal unit)^2
    (a squared envelope m + a cos(2 pi f t) reads a at f). With info=True, a third item: dict
    with the band used, whether the kurtogram chose it, its kurtosis and level, resolution_hz.
    """
    low, high = _band(band)
    f, a, meta = _core._envelope_spectrum(x, float(fs), low, high, float(max_frequency_hz), window)
    return (f, a, meta) if info else (f, a)


def kurtogram(x, fs, max_level=None, min_bandwidth_hz=0.0):
    """Fast kurtogram (Antoni 2007) of x sampled at fs [Hz].

    max_level: deepest binary level; None = floor(log2 len(x)) - 7, which is also the deepest
    allowed (8 for 32768 samples). min_bandwidth_hz: choose the best band among bands at least
    this wide. Returns {"max_level", "rows": [{"level", "bandwidth_hz", "kurtosis" (array,
    one value per band)}], "best_level", "best_center_hz", "best_bandwidth_hz", "best_kurtosis",
    "best_low_hz", "best_high_hz"}.
    """
    return _core._kurtogram(x, float(fs), int(max_level or 0), float(min_bandwidth_hz))


def features(x, fs=None, bearing=None, rpm=None, channel="x", band=None):
    """Condition-monitoring features, the row the `features` CLI prints (same keys, NaN as None).

    Either x: one channel (array) with fs [Hz], bearing (catalog id, for the fault lines) and
    rpm (shaft speed) -> one dict; or x: a Recording (fs, bearing and rpm taken from it unless
    given) -> a list with one dict per channel, exactly the CLI's JSON array for that file.
    band: (low_hz, high_hz) demodulation band; None = fast kurtogram. Keys: source, channel,
    time_s, shaft_speed_hz, the time_stats keys, <family>_peak_hz, _peak_amp, _snr for ftf, bpfo,
    bpfi, bsf (2xBSF), band_low_hz, band_high_hz.
    """
    low, high = _band(band)
    if isinstance(x, Recording):
        rows = []
        # The recording's own speed as it is, not via rpm (x * 60 / 60 need not round-trip).
        speed_hz = rpm / 60.0 if rpm is not None else x.shaft_speed_hz
        for name, samples in x.channels.items():
            rows += _json.loads(_core._features(
                samples, float(fs or x.sample_rate_hz), bearing or x.bearing, float(speed_hz),
                name, x.source_file, float(x.time_s), low, high))
        return rows
    if fs is None:
        raise ValueError("features(x, fs): give the sample rate fs [Hz] of the array x")
    return _json.loads(_core._features(x, float(fs), bearing or "", float(rpm or 0) / 60.0,
                                       channel, "", 0.0, low, high))[0]


def simulate(bearing="6205", rpm=None, load_n=None, fault=None, defect_width_mm=None,
             defect_depth_mm=None, duration_s=None, fs_hz=None, seed=None, params=None,
             ramp_s=None, discard_s=None, integrator="fast", out=None):
    """Simulate the 5-DoF bearing twin (the `simulate` CLI; docs/model.md).

    bearing: "6203", "6205" or "uer204". rpm [rpm], load_n [N], fault ("none", "outer",
    "inner", "ball"), defect_width_mm, defect_depth_mm, ramp_s: None keeps the value of the
    base parameters (params, a parameter JSON file, else the bearing's defaults). duration_s,
    fs_hz, seed, discard_s, integrator ("fast" or "reference"): as the CLI's flags (None keeps
    the CLI's default: 1 s at 12 kHz, seed 0, nothing discarded).
    out: also write the CLI's files (XJTU-SY CSV, .mat, .params.json) to this .csv path.
    Returns {"channels": {"horizontal", "vertical"} arrays in g, "sample_rate_hz", ...,
    "params": the parameter JSON (dict), "internal_rate_hz", "seed"}. ValueError for bad
    parameters, SolverError if the integration fails.
    """
    cmd = _core._SimulateCommand()
    cmd.bearing = str(bearing)
    if params is not None:
        cmd.params_path = _require_file(params, "parameter file")
    for name, value in (("rpm", rpm), ("load_n", load_n), ("defect_width_mm", defect_width_mm),
                        ("defect_depth_mm", defect_depth_mm), ("ramp_s", ramp_s)):
        if value is not None:
            setattr(cmd, name, float(value))
    if fault is not None:
        cmd.fault = str(fault)
    _set_given(cmd, duration_s=duration_s, fs_hz=fs_hz, seed=seed, discard_s=discard_s)
    if out is not None:
        cmd.out_csv = _os.fspath(out)
    d = _core._simulate(cmd, integrator, _command_line("simulate", {
        "bearing": bearing, "rpm": rpm, "load_n": load_n, "fault": fault, "seed": seed}))
    d["params"] = _json.loads(d.pop("params_json"))
    return d


def calibrate(dataset=None, run=None, data_root=None, folder=None, format=None, bearing=None,
              rpm=0.0, load_n=0.0, fault="outer", channel=None, law="seed-exponential",
              out=None, report=None, seed=None, no_synthetic=False, synthetic_snapshot_length=0,
              max_rows=None, max_snapshots=None, quiet=True):
    """Calibrate the twin on a run-to-failure run (the `calibrate` CLI; docs/calibration.md).

    Keyword arguments mirror the CLI's flags: dataset and run (--dataset NAME RUN), or folder
    with format, bearing, rpm, load_n; fault, channel, law ("seed-exponential" or "gebraeel"),
    seed, max_rows, max_snapshots (None keeps the CLI's default), no_synthetic (fail when the
    data are absent instead of calibrating a twin-generated run), synthetic_snapshot_length,
    quiet (no progress on stderr). out: the calibration JSON file (None = a temporary file, removed); report: a folder for
    report.md, report.html and the SVG plots. Returns the calibration JSON as a dict
    (docs/calibration.md), parsed from the file the job wrote.
    """
    job = _core._CalibrateJob()
    if dataset is not None:
        if run is None:
            raise ValueError("calibrate(dataset=...) needs run=..., e.g. dataset='xjtu', run='2_5'")
        job.dataset, job.run_id = str(dataset), str(run)
    if data_root is not None:
        job.data_root = _os.fspath(data_root)
    if folder is not None:
        job.folder = _os.fspath(folder)
    job.format = format or ""
    job.bearing = bearing or ""
    job.rpm, job.load_n, job.fault = float(rpm), float(load_n), str(fault)
    job.channel = channel or ""
    _set_given(job, seed=seed, max_rows=max_rows, max_snapshots=max_snapshots)
    job.synthetic_if_missing = not no_synthetic
    job.synthetic_snapshot_length = int(synthetic_snapshot_length)
    job.quiet = bool(quiet)
    if report is not None:
        job.report_dir = _os.fspath(report)
    job.command_line = _command_line("calibrate", {"dataset": dataset, "run": run,
                                                   "folder": folder, "seed": seed, "law": law})
    with _tempfile.TemporaryDirectory(prefix="bearingtwin-") as tmp:
        job.out = _os.fspath(out) if out is not None else _os.path.join(tmp, "calibration.json")
        return _json.loads(_core._calibrate(job, law))


def size(dataset=None, record=None, file=None, format=None, bearing=None, rpm=0.0, load_n=None,
         fault=None, channel=None, data_root=None, seed=None, json=None, report=None, quiet=True):
    """Estimate a defect width from one record through the twin (the `size` CLI; docs/size.md).

    Keyword arguments mirror the CLI's flags: dataset and record (--dataset cwru 234), or file
    with format, bearing, rpm (0 = the file's own), load_n (None = the record's, else the
    parameter set's, noted in the JSON), fault ("outer", "inner", "ball"; None = the catalog's);
    channel, data_root, seed, quiet. json: the result file (None = a temporary file, removed);
    report: a folder for report.md, report.html and the size-response plot.
    Returns the size JSON as a dict (defect_width_mm, lower95_mm, upper95_mm, the identified
    structure, provenance), parsed from the file the job wrote.
    """
    job = _core._SizeJob()
    if dataset is not None:
        if record is None:
            raise ValueError("size(dataset=...) needs record=..., e.g. dataset='cwru', record='234'")
        job.dataset, job.record_id = str(dataset), str(record)
    if file is not None:
        job.file = _require_file(file)
    job.format, job.bearing = format or "", bearing or ""
    job.rpm = float(rpm)
    if load_n is not None:
        job.load_n = float(load_n)
    job.fault = fault or ""
    job.channel = channel or ""
    if data_root is not None:
        job.data_root = _os.fspath(data_root)
    _set_given(job, seed=seed)
    if report is not None:
        job.report_dir = _os.fspath(report)
    job.quiet = bool(quiet)
    job.command_line = _command_line("size", {"dataset": dataset, "record": record,
                                              "file": file, "seed": seed})
    with _tempfile.TemporaryDirectory(prefix="bearingtwin-") as tmp:
        job.json_out = _os.fspath(json) if json is not None else _os.path.join(tmp, "size.json")
        return _json.loads(_core._size(job))


def update(dataset=None, record=None, holdout_dataset=None, file=None, holdout=None,
           holdout_rpm=None, format=None, bearing=None, rpm=0.0, load_n=0.0, fault="unknown", channel=None,
           data_root=None, seed=None, twin_seconds=None, max_steps=None, twin_replicates=None,
           bootstrap=None, resonator_hz=0.0, json=None, report=None, quiet=True):
    """Trace measured-vs-twin residuals to missing effects (the `update` CLI; docs/update.md).

    Keyword arguments mirror the CLI's flags: dataset and record (--dataset cwru 130),
    holdout_dataset (a list of (dataset, id) pairs), or file with holdout (list of files) and
    holdout_rpm (one speed per held-out file whose speed neither the file nor the catalog gives),
    format, bearing, rpm, load_n, fault; channel, data_root, seed, twin_seconds, max_steps,
    twin_replicates, bootstrap, resonator_hz, quiet (None keeps the CLI's default). json: also write the JSON there; report:
    a folder for report.md, report.html and the SVG plots. Returns the JSON report as a dict.
    """
    job = _core._UpdateJob()
    if dataset is not None:
        if record is None:
            raise ValueError("update(dataset=...) needs record=..., e.g. dataset='cwru', record='130'")
        job.dataset, job.record_id = str(dataset), str(record)
    if file is not None:
        job.file = _require_file(file)
    job.holdout_files = [_require_file(h) for h in (holdout or [])]
    job.holdout_rpm = [float(r) for r in (holdout_rpm or [])]
    job.holdout_records = [(str(d), str(i)) for d, i in (holdout_dataset or [])]
    job.format, job.bearing = format or "", bearing or ""
    job.rpm, job.load_n, job.fault = float(rpm), float(load_n), str(fault)
    job.channel = channel or ""
    if data_root is not None:
        job.data_root = _os.fspath(data_root)
    _set_given(job, seed=seed, twin_seconds=twin_seconds, max_steps=max_steps,
               twin_replicates=twin_replicates, bootstrap=bootstrap)
    job.resonator_hz = float(resonator_hz)
    if json is not None:
        job.json_out = _os.fspath(json)
    if report is not None:
        job.report_dir = _os.fspath(report)
    job.quiet = bool(quiet)
    job.command_line = _command_line("update", {"dataset": dataset, "record": record,
                                                "file": file, "seed": seed})
    return _json.loads(_core._update(job))
