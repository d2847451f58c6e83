"""Sweeps and studies: the command's own, in their results folders, read back as tables."""

import os

import numpy as np
import pytest

import opshock


@pytest.fixture
def coarse(coarse):
    """The coarse case with a shorter window: the points' runs are processes that plot."""
    return coarse.set("shock.duration_s", 0.2e-3)


def test_a_sweep_of_three_levels(tmp_path, coarse):
    result = opshock.sweep(coarse, g=[100, 200, 300], out=tmp_path / "sweep", jobs=2)
    assert list(result.arrays["shock_G"]) == [100.0, 200.0, 300.0]
    assert list(result.arrays["status"]) == ["ok"] * 3
    assert [p["name"] for p in result.points] == ["g+100", "g+200", "g+300"]
    for k, point in enumerate(result.points):
        assert point["summary"]["shock_g"] == result.arrays["shock_G"][k]
        assert point["summary"]["min_fly_height_nm"] == result.arrays["min_fly_height_nm"][k]
        assert point["history"]["time_s"][0] == 0.0
    # A level is the run of its case at that level.
    single = opshock.run(coarse, shock_g=200)
    assert np.array_equal(single.arrays["min_fly_height_m"],
                          result.points[1]["history"]["min_fly_height_m"])
    assert (tmp_path / "sweep" / "sweep.csv").is_file()
    assert result.folder == str(tmp_path / "sweep")


def test_bad_levels_are_a_config_error(coarse):
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.sweep(coarse, g="0:600:0")
    assert "--g" in str(caught.value)


def test_a_study_of_two_points(coarse):
    result = opshock.study(coarse, {"operating.rpm": [3600, 5400]})
    assert list(result.arrays["operating.rpm"]) == [3600.0, 5400.0]
    assert all(s == "ok" for s in result.arrays["status"])
    assert len(result.points) == 2 and result.folder is None
    assert all(p["summary"]["completed"] for p in result.points)


EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def test_fit_the_reference_modes(tmp_path):
    case = opshock.Case.default()
    result = opshock.fit(case, os.path.join(EXAMPLES, "suspension_modes_1inch.csv"),
                         out=tmp_path / "fit")
    assert result.report["ipopt_status"] == "SUCCESS" and result.report["converged"] is True
    assert isinstance(result.fitted, opshock.Case)
    # The command's fit of these modes (tests/test_cli.sh, case fit): 5.3866e-06 N m/rad.
    assert result.fitted["suspension.hinge_torsion_stiffness_Nm_per_rad"] == pytest.approx(
        5.3866e-6, rel=1e-4)
    assert (tmp_path / "fit" / "fitted.toml").is_file()
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.fit(case, os.path.join(EXAMPLES, "suspension_modes_1inch.csv"),
                    params=["no_such_stiffness"])
    assert "no_such_stiffness" in str(caught.value)
