"""Bad input raises afsim.ConfigError (a ValueError) and a failed simulation
afsim.SimulationError (a RuntimeError), each with the message `afsim` prints after
"afsim: error: " for the same options, where the CLI's option (--hr, --set 'KEY=VALUE') is
replaced by the Python keyword that gave the value (hr, set['KEY'])."""

import numpy as np
import pytest

import afsim
from conftest import cli_error


def test_unknown_key_is_a_value_error_with_the_cli_message(afsim_cli, tmp_path):
    expected = cli_error(afsim_cli, "run", "--set", "heart.lv.E_activ_mmHg_per_ml=2.5",
                         "--out", str(tmp_path / "o"))
    assert "unknown key 'heart.lv.E_activ_mmHg_per_ml'" in expected
    with pytest.raises(afsim.ConfigError) as e:
        afsim.run(set={"heart.lv.E_activ_mmHg_per_ml": 2.5})
    assert isinstance(e.value, ValueError)
    assert str(e.value) == expected.replace("--set 'heart.lv.E_activ_mmHg_per_ml=2.5':1",
                                            "set['heart.lv.E_activ_mmHg_per_ml']")
    with pytest.raises(afsim.ConfigError) as e:
        afsim.run(set=["heart.lv.E_activ_mmHg_per_ml=2.5"])
    assert str(e.value) == expected.replace("--set ", "set[0] ")


def test_heart_rate_outside_the_af_range_is_a_value_error_with_the_cli_message(afsim_cli,
                                                                                 tmp_path):
    expected = cli_error(afsim_cli, "run", "--hr", "170", "--out", str(tmp_path / "o"))
    with pytest.raises(ValueError) as e:
        afsim.run(hr=170)
    assert str(e.value) == expected
    assert "170" in expected
    # A study or comparison at that rate: the same message.
    for call in (lambda: afsim.study(hr=[70, 170], beats=1),
                 lambda: afsim.compare(hr=170, beats=1)):
        with pytest.raises(ValueError) as e:
            call()
        assert str(e.value) == expected


def test_heart_rate_outside_the_schema_has_one_message_naming_hr():
    message = "hr: key 'rhythm.hr_bpm' = 300 is out of range: must be [20, 250] bpm"
    for call in (lambda: afsim.run(rhythm="nsr", hr=300),
                 lambda: afsim.params(rhythm="nsr", hr=300),
                 lambda: afsim.study(rhythm="nsr", hr=[70, 300], beats=1),
                 lambda: afsim.compare(hr=[300], beats=1)):
        with pytest.raises(afsim.ConfigError) as e:
            call()
        assert str(e.value) == message


@pytest.mark.parametrize("call, message", [
    (lambda: afsim.run(seed=-1),
     "seed: key 'simulation.seed' = -1 is out of range: must be [0, 9.2e+18]"),
    (lambda: afsim.study(hr=70, seed=-1),
     "seed: key 'simulation.seed' = -1 is out of range: must be [0, 9.2e+18]"),
    (lambda: afsim.run(seed=2**64),
     "seed: key 'simulation.seed' = 18446744073709551616 is out of range: must be "
     "[0, 9.2e+18]"),
    (lambda: afsim.run(seed=1.5), "seed: must be an integer, got 1.5"),
    (lambda: afsim.run(beats=0),
     "beats: key 'simulation.beats' = 0 is out of range: must be [1, 1e+08]"),
    (lambda: afsim.run(transient=-1),
     "transient: key 'simulation.transient_beats' = -1 is out of range: must be "
     "[0, 1e+06]"),
    (lambda: afsim.run(rhythm="sinus"),
     "rhythm: key 'rhythm.kind' = \"sinus\" is not one of af, nsr, fixed, recorded"),
    (lambda: afsim.run(hr="fast"), "hr: must be a number, got 'fast'"),
    (lambda: afsim.run(preset=3), "preset: must be a string, got 3"),
    (lambda: afsim.run(preset="a\x01\nb"),
     "unknown preset 'a\\x01\\x0Ab' (available: anselmino2015-af, nsr, korakianitis-shi-2006)"),
    (lambda: afsim.run(set={"heart.lv.V0_ml": -1}),
     "set['heart.lv.V0_ml']: key 'heart.lv.V0_ml' = -1 is out of range: must be >= 0 ml"),
    (lambda: afsim.run(set="heart.lv.V0_ml=-1"),
     "set 'heart.lv.V0_ml=-1':1: key 'heart.lv.V0_ml' = -1 is out of range: must be >= 0 ml"),
    (lambda: afsim.run(set=["rhythm.hr_bpm=70", "heart.lv.V0_ml"]),
     "set[1] 'heart.lv.V0_ml': expected KEY=VALUE, e.g. rhythm.hr_bpm=90"),
    (lambda: afsim.run(set={"simulation.beats": 2**70}),
     "set['simulation.beats']: 1180591620717411303424 is out of range: must be a 64-bit integer"),
    (lambda: afsim.run(trace_beats=-1), "trace_beats: -1 is out of range: must be >= 0"),
    (lambda: afsim.run(trace_dt=0.5), "trace_dt: 0.5 is out of range: must be [1e-06, 0.1] s"),
    (lambda: afsim.study(hr=70, threads=300), "threads: 300 is out of range: must be [1, 256]"),
    (lambda: afsim.compare(hr=70, threads=0), "threads: 0 is out of range: must be [1, 256]"),
])
def test_messages_name_the_python_keyword_and_use_the_loaders_wording(call, message):
    with pytest.raises(afsim.ConfigError) as e:
        call()
    assert str(e.value) == message
    assert "--" not in str(e.value)


def test_study_and_compare_take_one_heart_rate_as_a_number():
    one = afsim.study(hr=75, beats=3, threads=1)
    assert one.heart_rates_bpm == [75.0]
    pd_equal = one.table.equals(afsim.study(hr=[75], beats=3, threads=1).table)
    assert pd_equal
    c = afsim.compare(hr=np.float64(75), beats=3, threads=1)
    assert c.af.heart_rates_bpm == [75.0]
    with pytest.raises(afsim.ConfigError, match=r"^hr: must be one heart rate or a "
                                                r"one-dimensional sequence of them, got an array "
                                                r"of shape \(1, 2\)$"):
        afsim.study(hr=[[70, 90]], beats=1)
    with pytest.raises(afsim.ConfigError, match=r"^hr\[1\]: must be a number, got 'fast'$"):
        afsim.study(hr=[70, "fast"], beats=1)


def test_an_rr_array_must_be_one_dimensional():
    with pytest.raises(afsim.ConfigError, match=r"^rr: must be a one-dimensional sequence of RR "
                                                r"intervals \[s\], got an array of shape "
                                                r"\(2, 3\)$"):
        afsim.run(rr=np.full((2, 3), 0.8))
    with pytest.raises(afsim.ConfigError, match=r"^rr: must be a one-dimensional sequence"):
        afsim.run(rr=0.8)
    with pytest.raises(afsim.ConfigError, match=r"^rr: must be a one-dimensional sequence"):
        afsim.run(rr=[0.8, "x"])


def test_negative_compliance_is_a_value_error_with_the_cli_message(afsim_cli, tmp_path):
    key = "systemic.artery.C_ml_per_mmHg"
    expected = cli_error(afsim_cli, "run", "--set", f"{key}=-1.6", "--out", str(tmp_path / "o"))
    assert key in expected
    python = expected.replace(f"--set '{key}=-1.6':1", f"set['{key}']")
    assert python.startswith(f"set['{key}']: key '{key}' = -1.6")
    with pytest.raises(ValueError) as e:
        afsim.run(set={key: -1.6})
    assert str(e.value) == python
    with pytest.raises(ValueError) as e:
        afsim.study(hr=[70], beats=1, set={key: -1.6})
    assert str(e.value) == python


def test_unknown_preset_and_bad_types_are_value_errors(afsim_cli):
    with pytest.raises(ValueError, match="no-such-preset"):
        afsim.run(preset="no-such-preset")
    with pytest.raises(ValueError, match="simulation.beats"):
        afsim.run(set={"simulation.beats": "many"})
    with pytest.raises(ValueError, match=r"^beats: must be an integer, got 2.5$"):
        afsim.run(beats=2.5)
    with pytest.raises(TypeError):
        afsim.run(set={"simulation.beats": [1, 2]})


def test_solver_failure_is_a_runtime_error_with_the_cli_message(afsim_cli, tmp_path):
    options = ["--set", "solver.max_step_s=0.0001", "--set", "solver.max_steps_per_beat=100",
               "--beats", "2", "--transient", "0"]
    expected = cli_error(afsim_cli, "run", *options, "--out", str(tmp_path / "o"))
    assert expected.startswith("simulation failed: ")
    with pytest.raises(afsim.SimulationError) as e:
        afsim.run(set={"solver.max_step_s": 0.0001, "solver.max_steps_per_beat": 100}, beats=2,
                  transient=0)
    assert isinstance(e.value, RuntimeError)
    assert str(e.value) == expected
