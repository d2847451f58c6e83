"""Cases: defaults, TOML in and out, keys set with the command's validation and messages, and
ConfigError's key, value, allowed values, file and line."""

import pytest

import opshock


def test_default_and_toml_round_trip(tmp_path):
    case = opshock.Case.default()
    assert case["operating.rpm"] == 3600
    text = case.to_toml()
    assert opshock.Case.from_toml(text) == case
    path = tmp_path / "case.toml"
    path.write_text(text)
    assert opshock.Case.from_toml(path) == case
    assert opshock.Case.from_toml(str(path)) == case


def test_set_and_get(coarse):
    coarse["operating.rpm"] = 5400
    coarse.set("shock.shape", "haversine").set({"shock.amplitude_G": 350.5})
    assert coarse["operating.rpm"] == 5400
    assert coarse["shock.shape"] == "haversine"
    assert coarse["shock.amplitude_G"] == 350.5
    assert coarse.overrides[-3:] == ["operating.rpm=5400", 'shock.shape="haversine"',
                                     "shock.amplitude_G=350.5"]
    assert opshock.Case.from_toml(coarse.to_toml()) == coarse
    with pytest.raises(KeyError):
        coarse["operating.nothing"]


def test_a_bad_value_names_key_value_and_allowed(cli):
    case = opshock.Case.default()
    with pytest.raises(opshock.ConfigError) as caught:
        case["operating.rpm"] = -5
    e = caught.value
    assert isinstance(e, ValueError)
    assert (e.key, e.value, e.file, e.line) == ("operating.rpm", -5, None, None)
    assert e.allowed == "a finite number in [1, 30000]"
    # The command's message for the same --set, word for word.
    done = cli("run", "--set", "operating.rpm=-5", check=False)
    assert done.returncode == 2
    assert e.problems[0] in done.stderr
    # The case is as it was.
    assert case["operating.rpm"] == 3600 and case == opshock.Case.default()


def test_unknown_key_and_wrong_type():
    case = opshock.Case.default()
    with pytest.raises(opshock.ConfigError) as caught:
        case["operating.rmp"] = 5400
    assert "operating.rpm" in str(caught.value)  # did you mean
    with pytest.raises(opshock.ConfigError) as caught:
        case["grid.nx"] = 2.5
    assert caught.value.key == "grid.nx" and caught.value.value == 2.5
    assert "integer" in caught.value.allowed
    with pytest.raises(opshock.ConfigError) as caught:
        case["shock.shape"] = "sawtooth"
    assert caught.value.key == "shock.shape" and "haversine" in caught.value.allowed


def test_errors_in_toml_text_and_files_name_the_line(tmp_path, cli):
    text = "[operating]\nrpm = 5400\n\n[grid]\nnx = -3\n"
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.Case.from_toml(text)
    e = caught.value
    assert (e.key, e.value, e.file, e.line) == ("grid.nx", -3, "<string>", 5)
    assert e.allowed is not None
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.Case.from_toml(path)
    e = caught.value
    assert (e.key, e.value, e.file, e.line) == ("grid.nx", -3, str(path), 5)
    done = cli("check-config", str(path), check=False)
    assert done.returncode == 2 and e.problems[0] in done.stderr
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.Case.from_toml(tmp_path / "missing.toml")
    assert "no such file" in str(caught.value)


def test_a_tabulated_pulse_refuses_shock_g(tmp_path, coarse):
    table = tmp_path / "pulse.csv"
    table.write_text("time_s,acceleration_G\n0,0\n1e-4,100\n2e-4,0\n")
    coarse.set({"shock.shape": "tabulated", "shock.table_file": table})
    with pytest.raises(opshock.ConfigError) as caught:
        opshock.run(coarse, shock_g=300)
    assert "--shock-g" in str(caught.value)


def test_the_version_is_the_command_s(cli):
    assert cli("--version").stdout.splitlines()[0] == f"opshock {opshock.__version__}"
