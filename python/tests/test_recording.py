"""Recordings (C3D, TRC, CSV), OpenSim tables and marker processing, against the
C++ reader's values and OpenSim's own extraction of the same trial."""

import numpy as np
import pytest

import bodytwin as bt
from conftest import data, reference

WALKING5 = data("c3d", "walking5.c3d")


@pytest.fixture(scope="module")
def walking5():
    with pytest.warns(UserWarning, match="FORCE_PLATFORM:ORIGIN z"):
        return bt.read_recording(WALKING5)


# walking5: Intel floats, two plates; s02_dec_real: DEC floats, nine events.
@pytest.mark.filterwarnings("ignore:.*ORIGIN z is")
@pytest.mark.parametrize("path", [WALKING5, data("c3d", "s02_dec_real.c3d")])
def test_reading_equals_cpp(path):
    ref = reference("recording", path)
    r = bt.read_recording(path)
    assert r.format == "c3d" and r.source == path
    assert r.frames == ref["frames"] and r.point_rate == ref["point_rate"] and r.analog_rate == ref["analog_rate"]
    assert r.marker_names == ref["marker_names"]
    markers = r.markers
    assert markers.shape == (ref["frames"], len(ref["marker_names"]), 3) and markers.dtype == np.float64
    expected = np.array(ref["marker_samples"], dtype=float).transpose(1, 0, 2)  # None (missing) -> NaN
    np.testing.assert_array_equal(markers[ref["sample_frames"]], expected)
    assert len(r.force_plates) == len(ref["plates"])
    for plate, p in zip(r.force_plates, ref["plates"]):
        np.testing.assert_array_equal(plate.force[p["sample"]], p["force"])
        assert plate.peak_normal_force() == p["peak_normal_force"]
    assert [(e["label"], e["context"], e["time"]) for e in r.events] == [
        (e["label"], e["context"], e["time"]) for e in ref["events"]]
    assert r.analog_labels == [a["label"] for a in ref["analogs"]]
    assert r.analog_units == [a["unit"] for a in ref["analogs"]]
    if ref["analogs"]:
        np.testing.assert_array_equal(r.analogs[len(r.analogs) // 2], [a["middle"] for a in ref["analogs"]])


def test_walking5_plates_equal_opensims_extraction(walking5):
    # data/opensim/std_cop_walking5_grfs.sto: force [N], centre of pressure [mm]
    # and free moment [N*mm] per plate, from OpenSim's C3DFileAdapter.
    table = bt.read_opensim_table(data("opensim", "std_cop_walking5_grfs.sto"))
    loaded = 0
    for row, t in enumerate(table.time):
        s = round(t * walking5.analog_rate)
        for p, plate in enumerate(walking5.force_plates):
            col = lambda q, axis: table.values[row, table.labels.index(f"{q}{p + 1}_{axis}")]
            if col("f", 3) < 20:
                continue  # unloaded: no centre of pressure
            loaded += 1
            np.testing.assert_allclose(plate.force[s], [col("f", a) for a in (1, 2, 3)], atol=1e-6)
            np.testing.assert_allclose(1e3 * plate.cop[s, :2], [col("p", a) for a in (1, 2)], atol=1e-6)
            assert plate.moment[s, 2] == pytest.approx(1e-3 * col("m", 3), abs=1e-6)
    assert loaded > 10


def test_recording_attributes(walking5):
    r = walking5
    assert r.time.shape == (r.frames,)
    assert r.time[1] - r.time[0] == pytest.approx(1 / r.point_rate)
    assert r.analogs.shape == (r.frames * int(r.analog_rate / r.point_rate), len(r.analog_labels))
    assert len(r.analog_units) == len(r.analog_labels)
    assert r.residuals.shape == (r.frames, len(r.marker_names))
    name = r.marker_names[3]
    np.testing.assert_array_equal(r.marker(name), r.markers[:, 3])
    plate = r.force_plates[0]
    assert plate.corners.shape == (4, 3) and plate.normal == pytest.approx([0, 0, 1])
    np.testing.assert_allclose(plate.normal_force, plate.force @ plate.normal)
    assert r.parameter("POINT", "RATE") == [r.point_rate]
    assert r.parameter("POINT", "LABELS")[:2] == r.marker_names[:2]
    assert r.parameter("POINT", "NO_SUCH") is None
    assert r.missing_samples == int(np.isnan(r.markers[..., 0]).sum())
    with pytest.raises(bt.InputError, match="NOSUCH"):
        r.marker("NOSUCH")


@pytest.mark.filterwarnings("ignore:.*ORIGIN z is")  # the copy keeps the source's plates
@pytest.mark.parametrize("ext,tol", [("c3d", 0.0), ("trc", 1e-5), ("csv", 1e-5)])
def test_write_read_round_trip(walking5, scratch, ext, tol):
    path = str(scratch / f"walking5.{ext}")
    walking5.write(path)
    again = bt.read_recording(path)
    assert again.marker_names == walking5.marker_names
    np.testing.assert_allclose(again.markers, walking5.markers, rtol=0, atol=tol)  # NaN where NaN
    np.testing.assert_allclose(again.time, walking5.time, atol=1e-9)


def test_from_markers_and_edit(scratch):
    rate = 100.0
    t = np.arange(50) / rate
    pos = np.zeros((50, 2, 3))
    pos[:, 0, 0] = np.sin(2 * np.pi * t)
    pos[:, 1, 2] = 1.0
    pos[10:14, 0, :] = np.nan
    rec = bt.Recording.from_markers(["A", "B"], pos, rate)
    assert rec.frames == 50 and rec.missing_samples == 4
    np.testing.assert_array_equal(rec.markers, pos.astype(np.float32))  # stored in single precision
    report = bt.gap_report(rec)
    assert report["markers"][0]["gaps"] == [(10, 4)] and report["markers"][1]["missing"] == 0
    summary = bt.fill_gaps(rec, max_gap=5)
    assert summary["filled_spline"] == 4 and summary["still_missing"] == 0
    np.testing.assert_allclose(rec.markers[10:14, 0, 0], np.sin(2 * np.pi * t[10:14]), atol=2e-3)
    edited = rec.markers
    edited[:, 1, 2] = 2.0
    rec.markers = edited
    assert rec.markers[0, 1, 2] == 2.0
    with pytest.raises(bt.InputError, match=r"shape \(50, 2, 3\)"):
        rec.markers = np.zeros((3, 2, 3))
    path = str(scratch / "two.csv")
    rec.write(path)
    assert bt.read_recording(path).markers[5, 1, 2] == 2.0


def test_filter_and_resample():
    rate = 200.0
    t = np.arange(400) / rate
    slow, fast = np.sin(2 * np.pi * 1.0 * t), 0.2 * np.sin(2 * np.pi * 40.0 * t)
    smooth = bt.butterworth(slow + fast, rate, cutoff_hz=6.0)
    assert np.abs(smooth - slow)[40:-40].max() < 0.01  # 40 Hz removed, 1 Hz kept without lag
    pos = np.zeros((400, 1, 3))
    pos[:, 0, 0] = slow + fast
    rec = bt.Recording.from_markers(["A"], pos, rate)
    bt.filter_recording(rec, cutoff_hz=6.0)
    np.testing.assert_allclose(rec.markers[:, 0, 0], smooth, atol=1e-6)  # float storage
    half = bt.resample(rec, 100.0)
    assert half.point_rate == 100.0 and half.frames == 200
    with pytest.raises(bt.InputError, match="cut-off"):
        bt.butterworth(slow, rate, cutoff_hz=150.0)


def test_opensim_table_round_trip(scratch):
    with pytest.warns(UserWarning, match="ground_force_vx"):  # both feet's columns are named alike
        ik = bt.read_opensim_table(data("opensim", "subject01_walk1_ik.mot"))
    assert ik.in_degrees is None and ik.header["datarows"] == "73"  # the old SIMM header
    assert bt.read_opensim_table(data("opensim", "subject02_grf_HiFreq.mot")).in_degrees is True
    assert ik.values.shape == (len(ik.time), len(ik.labels))
    knee = ik.column("knee_angle_r")
    assert knee.shape == ik.time.shape
    path = str(scratch / "ik.mot")
    ik.write(path)
    with pytest.warns(UserWarning, match="columns appear twice"):
        again = bt.read_opensim_table(path)
    assert again.labels == ik.labels and again.name == ik.name
    np.testing.assert_array_equal(again.values, ik.values)
    made = bt.OpenSimTable("made", ["a", "b"], [0.0, 0.1], np.array([[1.0, 2.0], [3.0, 4.0]]), in_degrees=False)
    made.write(str(scratch / "made.sto"))
    assert bt.read_opensim_table(str(scratch / "made.sto")).column("b").tolist() == [2.0, 4.0]
    with pytest.raises(KeyError):
        ik.column("no_such_column")
