"""Tests of the Python module `bearingtwin` on the shared real data (docs/python.md).

Each result is checked against a value computed another way: the CLI's own output for the same
inputs, numpy/scipy on the same samples, or the twin's known fault frequency. Run by ctest
(tests/ecosystem/CMakeLists.txt) with PYTHONPATH=build/python and BT_BIN_DIR=build/bin.
"""

import itertools
import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
import scipy.stats

import bearingtwin as bt

BIN = Path(os.environ.get("BT_BIN_DIR", "build/bin"))
ROOT = Path(os.environ.get("BT_DATA_ROOT", Path(__file__).resolve().parents[3] / "shared" / "datasets"))
CWRU_130 = ROOT / "cwru" / "130.mat"  # Outer race 0.007 in, 6205 drive end, 1797 rpm.

needs_cwru = pytest.mark.skipif(not CWRU_130.exists(), reason=f"missing {CWRU_130}")
needs_xjtu = pytest.mark.skipif(not (ROOT / "xjtu-sy-excerpt").exists(),
                                reason=f"missing {ROOT / 'xjtu-sy-excerpt'}")


def cli(*args):
    r = subprocess.run([str(BIN / args[0]), *args[1:]], capture_output=True, text=True, check=True)
    return r.stdout


def same_json_except_command_line(a, b):
    # The provenance names the call: a CLI command line or a Python call. Nothing else differs.
    a, b = json.loads(json.dumps(a)), json.loads(json.dumps(b))
    a["provenance"].pop("command_line")
    b["provenance"].pop("command_line")
    return a == b


@pytest.fixture(scope="module")
def cwru():
    return bt.read(CWRU_130)


def test_help_and_docstrings():
    public = [getattr(bt, n) for n in bt.__all__]
    assert all(f.__doc__ and len(f.__doc__) > 40 for f in public)
    assert "read_dataset" in bt.__doc__ and bt.__version__ == cli("freqs", "--version").split()[2][:-1]


@needs_cwru
def test_read_without_copy(cwru):
    de = cwru.channels["DE"]
    assert de.dtype == np.float64 and de.ndim == 1 and len(de) > 100_000
    assert not de.flags["OWNDATA"]  # numpy holds the C++ buffer, not a copy.
    assert cwru.sample_rate_hz == 12000.0 and cwru.units["DE"] == "g"
    # The record's own RPM variable (1796 or so), within 1% of the catalog's nominal 1797.
    assert abs(cwru.shaft_speed_hz * 60 - 1797) < 18


@needs_cwru
def test_read_dataset_record_equals_read(cwru):
    (rec,) = list(bt.read_dataset("cwru", "130", data_root=ROOT))
    np.testing.assert_array_equal(rec.channels["DE"], cwru.channels["DE"])
    assert rec.bearing == "6205" and rec.fault == "outer"


@needs_xjtu
def test_read_dataset_run_in_time_order():
    snaps = list(bt.read_dataset("xjtu", "2_5", data_root=ROOT))
    assert len(snaps) == 32
    times = [s.time_s for s in snaps]
    assert times[0] == 0 and all(b > a for a, b in zip(times, times[1:]))
    assert set(snaps[0].channels) == {"horizontal", "vertical"} and snaps[0].sample_rate_hz == 25600


@pytest.mark.skipif(not (ROOT / "femto").exists(), reason="no FEMTO data")
def test_read_dataset_is_lazy_on_a_long_run():
    first = list(itertools.islice(bt.read_dataset("femto", "1_2", data_root=ROOT), 3))
    assert [len(s.channels["horizontal"]) for s in first] == [2560] * 3
    assert first[1].time_s == pytest.approx(10.0, abs=0.5)  # One snapshot every 10 s.


def test_fault_frequencies_equal_freqs_cli_and_formula():
    f = bt.fault_frequencies("6205", 1797)
    j = json.loads(cli("freqs", "--bearing", "6205", "--rpm", "1797", "--json"))
    assert (f["ftf"], f["bpfo"], f["bpfi"], f["bsf"], f["bsf_2x"]) == (
        j["ftf_hz"], j["bpfo_hz"], j["bpfi_hz"], j["bsf_spin_hz"], j["bsf_2x_hz"])
    r = j["ball_diameter_m"] / j["pitch_diameter_m"] * math.cos(j["contact_angle_rad"])
    fr = 1797 / 60
    assert f["bpfo"] == pytest.approx(j["num_balls"] / 2 * fr * (1 - r), rel=1e-12)
    assert f["bpfi"] == pytest.approx(j["num_balls"] / 2 * fr * (1 + r), rel=1e-12)


@needs_cwru
def test_time_stats_against_numpy(cwru):
    x = cwru.channels["DE"]
    s = bt.time_stats(x)
    assert s["rms"] == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-12)
    assert s["kurtosis"] == pytest.approx(scipy.stats.kurtosis(x, fisher=False), rel=1e-10)
    assert s["skewness"] == pytest.approx(scipy.stats.skew(x), rel=1e-9)
    assert s["crest_factor"] == pytest.approx(np.max(np.abs(x)) / s["rms"], rel=1e-12)


@needs_cwru
def test_envelope_spectrum_against_scipy(cwru):
    x = cwru.channels["DE"][: 1 << 16]
    fs = cwru.sample_rate_hz
    f, a, info = bt.envelope_spectrum(x, fs, info=True)
    assert info["band_from_kurtogram"] and f.shape == a.shape
    low, high = info["band_low_hz"], info["band_high_hz"]
    # scipy's squared envelope on the same band: zero-phase Butterworth band-pass, Hilbert
    # analytic signal, |z|^2 without its mean, Hann-windowed DFT on the same k fs / N grid.
    sos = scipy.signal.butter(8, [max(low, 1.0), min(high, fs / 2 - 1)], "bandpass", fs=fs,
                              output="sos")
    env = np.abs(scipy.signal.hilbert(scipy.signal.sosfiltfilt(sos, x))) ** 2
    w = scipy.signal.get_window("hann", len(x))
    ref = np.abs(np.fft.rfft((env - env.mean()) * w))
    ref_f = np.fft.rfftfreq(len(x), 1 / fs)
    bpfo = bt.fault_frequencies("6205", 60 * cwru.shaft_speed_hz)["bpfo"]

    def peak(freq, amp):
        sel = (freq > 0.95 * bpfo) & (freq < 1.05 * bpfo)
        return freq[sel][np.argmax(amp[sel])]

    resolution = fs / len(x)
    assert np.diff(f[:3]) == pytest.approx([resolution] * 2)
    assert abs(peak(f, a) - peak(ref_f, ref)) <= resolution + 1e-9
    assert abs(peak(f, a) - bpfo) < 0.02 * bpfo  # The outer-race line, 1-2% slip at most.


@needs_cwru
def test_kurtogram_structure_and_best_band(cwru):
    x = cwru.channels["DE"][: 1 << 15]
    k = bt.kurtogram(x, cwru.sample_rate_hz)
    assert k["max_level"] == 15 - 7
    for row in k["rows"]:
        assert row["bandwidth_hz"] == pytest.approx(cwru.sample_rate_hz / 2 ** (row["level"] + 1))
        assert len(row["kurtosis"]) == round(2 ** row["level"])
    assert k["best_kurtosis"] == max(float(np.max(r["kurtosis"])) for r in k["rows"])
    with pytest.raises(ValueError, match="max_level"):
        bt.kurtogram(x, cwru.sample_rate_hz, max_level=12)


@needs_cwru
def test_features_equal_cli_json(cwru):
    ours = bt.features(cwru)
    assert ours == json.loads(cli("features", "--file", str(CWRU_130), "--json"))
    (rec,) = bt.read_dataset("cwru", "130", data_root=ROOT)
    assert bt.features(rec) == json.loads(
        cli("features", "--dataset", "cwru", "130", "--data-root", str(ROOT), "--json"))
    one = bt.features(cwru.channels["DE"], cwru.sample_rate_hz, bearing="6205",
                      rpm=60 * cwru.shaft_speed_hz)
    de = next(r for r in ours if r["channel"] == "DE")
    # The array call takes rpm, and rpm / 60 may differ from the file's speed in the last bit.
    assert one["channel"] == "x" and one.keys() == de.keys()
    for k in de.keys() - {"source", "channel"}:
        assert (one[k] is None and de[k] is None) or one[k] == pytest.approx(de[k], rel=1e-9), k


def test_simulate_equals_cli_and_round_trips_to_features(tmp_path):
    kw = dict(bearing="6205", rpm=1797, load_n=900, fault="outer", defect_width_mm=0.5,
              duration_s=0.5, seed=3)
    sim = bt.simulate(**kw)
    v = sim["channels"]["vertical"]
    assert sim["sample_rate_hz"] == 12000 and len(v) == 6000 and not v.flags["OWNDATA"]
    assert sim["params"]["defect"]["width_m"] == pytest.approx(0.5e-3)
    out = tmp_path / "sim.csv"
    cli("simulate", "--bearing", "6205", "--rpm", "1797", "--load", "900", "--fault", "outer",
        "--defect-width-mm", "0.5", "--duration", "0.5", "--seed", "3", "--out", str(out))
    # The CLI's .mat holds the vertical channel as DE, in doubles: bit-identical samples.
    mat = bt.read(out.with_suffix(".mat"), format="cwru", sample_rate_hz=sim["sample_rate_hz"])
    np.testing.assert_array_equal(mat.channels["DE"], v)
    row = bt.features(v, sim["sample_rate_hz"], bearing="6205", rpm=1797)
    bpfo = bt.fault_frequencies("6205", 1797)["bpfo"]
    assert abs(row["bpfo_peak_hz"] - bpfo) < 0.02 * bpfo
    assert row["bpfo_snr"] > row["bpfi_snr"]


@needs_xjtu
def test_calibrate_equals_cli(tmp_path):
    ours = bt.calibrate(dataset="xjtu", run="2_5", data_root=ROOT, no_synthetic=True,
                        report=tmp_path / "report")
    cli("calibrate", "--dataset", "xjtu", "2_5", "--data-root", str(ROOT), "--no-synthetic",
        "--quiet", "--out", str(tmp_path / "cli.json"))
    assert same_json_except_command_line(ours, json.loads((tmp_path / "cli.json").read_text()))
    assert ours["provenance"]["command_line"].startswith("python: bearingtwin.calibrate(")
    assert (tmp_path / "report" / "report.md").exists()
    assert (tmp_path / "report" / "report.html").exists()


@needs_cwru
def test_update_equals_cli(tmp_path):
    opts = dict(twin_seconds=0.2, max_steps=1, twin_replicates=1, bootstrap=0, seed=2)
    ours = bt.update(dataset="cwru", record="130", data_root=ROOT, **opts)
    cli("update", "--dataset", "cwru", "130", "--data-root", str(ROOT), "--twin-seconds", "0.2",
        "--max-steps", "1", "--twin-replicates", "1", "--bootstrap", "0", "--seed", "2",
        "--quiet", "--json", str(tmp_path / "cli.json"))
    assert same_json_except_command_line(ours, json.loads((tmp_path / "cli.json").read_text()))
    assert ours["initial"]["fit"]["fault_frequency_error_pct"] is not None


@needs_cwru
def test_size_equals_cli(tmp_path):
    ours = bt.size(dataset="cwru", record="234", data_root=ROOT, seed=3, report=tmp_path / "report")
    cli("size", "--dataset", "cwru", "234", "--data-root", str(ROOT), "--seed", "3", "--quiet",
        "--json", str(tmp_path / "cli.json"))
    assert same_json_except_command_line(ours, json.loads((tmp_path / "cli.json").read_text()))
    assert ours["lower95_mm"] <= ours["defect_width_mm"] <= ours["upper95_mm"]
    assert (tmp_path / "report" / "report.html").exists()
    with pytest.raises(ValueError, match="record"):
        bt.size(dataset="cwru")


def test_bad_input_names_the_file(tmp_path):
    missing = tmp_path / "absent.mat"
    with pytest.raises(FileNotFoundError) as e:
        bt.read(missing)
    assert isinstance(e.value, OSError) and e.value.filename == str(missing)
    bad = tmp_path / "broken.mat"
    bad.write_bytes(b"MATLAB 5.0 MAT-file" + b"\0" * 200)
    with pytest.raises(ValueError, match="broken.mat"):
        bt.read(bad)
    csv = tmp_path / "1.csv"
    csv.write_text("Horizontal_vibration_signals,Vertical_vibration_signals\n0.1,oops\n")
    with pytest.raises(ValueError, match=r"1\.csv.*line 2"):
        bt.read(csv, format="xjtu")
    with pytest.raises(ValueError, match="finite"):
        bt.time_stats(np.array([1.0, np.nan]))
    with pytest.raises(ValueError, match="nosuch"):
        bt.fault_frequencies("nosuch", 1000)
    with pytest.raises(FileNotFoundError):
        bt.simulate(params=tmp_path / "none.json")
    assert issubclass(bt.SolverError, RuntimeError)
