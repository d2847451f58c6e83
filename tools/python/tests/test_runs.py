"""Runs through the module against the command: the same histories bit for bit, the same files,
interruption, progress, errors of a failed run, the steady air bearing and the modes."""

import json
import os
import signal
import threading

import numpy as np
import pytest

import opshock
from conftest import COARSE, coarse_sets, read_history

# summary.json's keys that time the run (the only ones two identical runs may differ in).
TIMING_KEYS = {"assembly_time_s", "factorization_time_s", "solve_time_s", "newton_time_s",
               "wall_time_s"}


def assert_same_history(result, path):
    columns, data = read_history(path)
    assert result.columns == columns
    for k, name in enumerate(columns):
        ours = result.arrays[name]
        assert ours.dtype == np.float64 and ours.shape == data[k].shape, name
        # Bit for bit: the same doubles (NaN where the file has nan).
        assert np.array_equal(ours.view(np.uint64), data[k].view(np.uint64)) or \
            np.array_equal(ours, data[k], equal_nan=True), name


def assert_same_summary(ours, theirs):
    assert {k: v for k, v in ours.items() if k not in TIMING_KEYS} == \
        {k: v for k, v in theirs.items() if k not in TIMING_KEYS}


@pytest.mark.long
def test_default_run_equals_the_command_bit_for_bit(tmp_path, cli):
    result = opshock.run(opshock.Case.default())
    cli("run", "--out", "ref", "--quiet")
    assert_same_history(result, tmp_path / "ref" / "history.csv")
    with open(tmp_path / "ref" / "summary.json", encoding="utf-8") as f:
        assert_same_summary(result.summary, json.load(f))
    assert result.completed and not result.interrupted


def test_changed_case_equals_the_command_bit_for_bit(tmp_path, cli, coarse):
    coarse["operating.rpm"] = 5400
    result = opshock.run(coarse, shock_g=300, out=tmp_path / "py")
    cli("run", *coarse_sets(), "--set", "operating.rpm=5400", "--shock-g", "300",
        "--out", "ref", "--quiet")
    assert_same_history(result, tmp_path / "ref" / "history.csv")
    # With out=..., the command's files, history.csv byte for byte.
    with open(tmp_path / "py" / "history.csv", "rb") as a, \
            open(tmp_path / "ref" / "history.csv", "rb") as b:
        assert a.read() == b.read()
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "ref"))
    with open(tmp_path / "ref" / "summary.json", encoding="utf-8") as f:
        assert_same_summary(result.summary, json.load(f))
    assert result.folder == str(tmp_path / "py")


def test_arrays_view_one_buffer(coarse):
    result = opshock.run(coarse)
    base = result.arrays["time_s"].base
    assert base is not None
    assert all(a.base is base for a in result.arrays.values())
    assert not result.arrays["time_s"].flags.owndata
    if opshock._has_pandas():
        assert np.shares_memory(result.history["time_s"].to_numpy(), base)
    assert result.summary["shock_g"] == 200
    assert result.impacts == result.summary["impacts"] == []  # no impact at +200 G
    assert np.all(np.diff(result.arrays["time_s"]) > 0)


def test_keyboard_interrupt_keeps_the_partial_result(tmp_path, coarse):
    sent = []

    def progress(p):
        if not sent:  # SIGINT to the process from another thread, once the run has begun
            sent.append(p.time_s)
            threading.Thread(target=os.kill, args=(os.getpid(), signal.SIGINT)).start()

    with pytest.raises(KeyboardInterrupt) as caught:
        opshock.run(coarse, out=tmp_path / "stopped", progress=progress)
    result = caught.value.result
    assert result.interrupted and not result.completed
    assert result.message.startswith("interrupted by KeyboardInterrupt")
    rows = len(result.arrays["time_s"])
    assert 2 <= rows
    assert result.arrays["time_s"][-1] < COARSE["shock.duration_s"]
    # The folder holds the run up to there, as the command's after SIGINT.
    with open(tmp_path / "stopped" / "summary.json", encoding="utf-8") as f:
        summary = json.load(f)
    assert summary["interrupted"] is True and summary["completed"] is False
    _, data = read_history(tmp_path / "stopped" / "history.csv")
    assert data.shape[1] == rows


def test_progress_is_called_and_its_exception_stops_the_run(coarse):
    seen = []
    opshock.run(coarse, progress=seen.append)
    assert len(seen) > 10 and seen[-1].time_s == pytest.approx(seen[-1].end_time_s)
    assert all(b.time_s > a.time_s for a, b in zip(seen, seen[1:]))

    class Enough(Exception):
        pass

    def stop_at_tenth(p, calls=[]):
        calls.append(p)
        if len(calls) == 10:
            raise Enough()

    with pytest.raises(Enough) as caught:
        opshock.run(coarse, progress=stop_at_tenth)
    assert caught.value.result.interrupted
    assert len(caught.value.result.arrays["time_s"]) == 11  # the initial state and ten steps


def test_the_gil_is_released_while_running(coarse):
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        opshock.run(coarse)
    finally:
        done.set()
        counter.join()
    assert len(ticks) > 50


def test_a_failed_run_raises_computation_error(coarse):
    coarse["solver.newton_max_iterations"] = 1
    with pytest.raises(opshock.ComputationError) as caught:
        opshock.run(coarse)
    assert "the steady flying attitude did not converge" in str(caught.value)
    assert str(caught.value) == caught.value.result.message
    assert not caught.value.result.completed
    assert caught.value.result.summary["max_nominal_fly_height_nm"] is None


def test_fly_gives_fields_on_the_cells(coarse):
    f = opshock.fly(coarse)
    assert f.pressure_Pa.shape == (20, 24) == f.gap_m.shape == f.recess_depth_m.shape
    assert f.x_m.shape == (24,) and f.y_faces_m.shape == (21,)
    assert f.stiffness.shape == (3, 3) and f.stiffness[0, 0] > 0
    assert f.attitude["nominal_fly_height_m"] * 1e9 == pytest.approx(
        f.steady["nominal_fly_height_nm"], rel=1e-12)
    assert np.all(f.gap_m > 0) and np.all(f.pressure_Pa > 0)
    assert np.allclose(f.gauge_pressure_Pa, f.pressure_Pa - f.pressure_Pa.min() +
                       f.gauge_pressure_Pa.min())
    fixed = opshock.fly(coarse, fixed=(10.0, 150.0, 0.0))
    assert fixed.steady["mode"] == "fixed"


def test_modes(coarse):
    m = opshock.modes(coarse)
    assert m["rpm"] == 3600
    assert len(m["disk"]) > 0 and all(d["frequency_Hz"] > 0 for d in m["disk"])
    assert len(m["suspension"]) > 0


def test_without_pandas_the_history_is_the_dict(monkeypatch, coarse):
    monkeypatch.setattr(opshock, "_has_pandas", lambda: False)
    result = opshock.run(coarse, shock_g=-100)
    assert result.history is result.arrays
    assert result.summary["shock_g"] == -100


def test_keyboard_interrupt_without_a_progress_callback(coarse):
    # A 3 ms window: a run of seconds; SIGINT from a thread a tenth of a second into it.
    coarse["shock.duration_s"] = 3e-3
    timer = threading.Timer(0.1, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt) as caught:
            opshock.run(coarse)
    finally:
        timer.cancel()
    result = caught.value.result
    assert result.interrupted and 1 <= len(result.arrays["time_s"])
    assert result.arrays["time_s"][-1] < 3e-3


def test_runs_in_two_threads_equal_the_run_alone(coarse):
    alone = opshock.run(coarse, shock_g=300)
    results = {}
    threads = [threading.Thread(target=lambda k=k: results.__setitem__(
        k, opshock.run(coarse, shock_g=300))) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results.values():
        for name in alone.columns:
            assert np.array_equal(r.arrays[name], alone.arrays[name], equal_nan=True), name


def test_no_computation_inside_a_callback(coarse):
    def nested(p):
        opshock.fly(coarse)

    with pytest.raises(opshock.ComputationError) as caught:
        opshock.run(coarse, progress=nested)
    assert "inside another" in str(caught.value)
    assert caught.value.result.interrupted
