"""The wind file (flutterlab.wind.read_wind): the shipped benchmark wind files hold the benchmark's load cases,
a coefficient table is found relative to the wind file, and every mistake names the file and the key."""

import json

import pytest

from flutterlab import StaticCoefficients, Turbulence
from flutterlab.errors import FlutterlabError, WindDataError
from flutterlab.wind import read_wind

from shipped import DATA

CASES = json.loads((DATA / "benchmark" / "iabse_tg31_buffeting_cases.json").read_text())["steps"]


@pytest.mark.parametrize("step", ["11a", "11c", "2a"])
def test_the_shipped_wind_files_are_the_benchmark_load_cases(step):
    wind = read_wind(DATA / "wind" / f"iabse_tg31_{step}_wind.json")
    case = CASES[step]
    assert wind.turbulence == Turbulence(**case["turbulence"])
    expected = StaticCoefficients(B=31.0, D=case["D"], **case["coefficients"])
    for name in ("B", "D", "CD", "CL", "CM", "dCD", "dCL", "dCM"):
        assert getattr(wind.coefficients, name) == getattr(expected, name)
    assert wind.admittance == "davenport"  # the benchmark's, on every force component


def _write(tmp_path, data, name="wind.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


TURBULENCE = {"Iu": 0.1, "Iw": 0.05, "Lux": 200.0, "Lwx": 20.0}


def test_a_coefficient_table_relative_to_the_wind_file(tmp_path):
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables" / "c.csv").write_text("# B = 31\n# D = 4\nincidence,CD,CL,CM\n-2,0.5,-0.1,0.0\n"
                                               "0,0.5,0.0,0.02\n2,0.5,0.1,0.04\n")
    path = _write(tmp_path, {"turbulence": TURBULENCE, "coefficients": {"file": "tables/c.csv", "incidence": 1}})
    wind = read_wind(path)
    assert wind.coefficients.CL == pytest.approx(0.05) and wind.coefficients.B == 31.0
    assert wind.coefficients.dCL == pytest.approx(0.05 * 180 / 3.141592653589793)  # per radian
    assert wind.admittance == "unity"                                                # the default
    assert read_wind(_write(tmp_path, {"turbulence": TURBULENCE}, "bare.json")).coefficients is None


@pytest.mark.parametrize("data, words", [
    ({}, ["missing 'turbulence'"]),
    ({"turbulence": {"Iu": 0.1}}, ["turbulence", "missing 'Iw'"]),
    ({"turbulence": {**TURBULENCE, "Luxx": 3}}, ["turbulence", "unknown key 'Luxx'", "did you mean 'Lux'"]),
    ({"turbulence": {**TURBULENCE, "Iu": "10%"}}, ["turbulence.Iu must be a number"]),
    ({"turbulence": {**TURBULENCE, "Iu": 10}}, ["turbulence", "ratios"]),
    ({"turbulence": {**TURBULENCE, "spectrum": "karman"}}, ["turbulence", "spectrum", "von_karman"]),
    ({"turbulence": TURBULENCE, "admittance": "daveport"}, ["admittance", "did you mean 'davenport'"]),
    ({"turbulence": TURBULENCE, "coefficients": {"B": 31, "D": 4, "CD": 1}}, ["coefficients", "missing 'CL'"]),
    ({"turbulence": TURBULENCE, "coefficients": {"B": -31, "D": 4, "CD": 1, "CL": 0, "CM": 0}},
     ["coefficients", "B = -31 m must be positive"]),
    ({"turbulence": TURBULENCE, "coefficients": {"B": 31, "D": 4, "CD": -0.36, "CL": 0, "CM": 0}},
     ["coefficients: CD = -0.36 is negative", "check its sign"]),
    ({"turbulence": TURBULENCE, "coefficients": "nothing.csv"}, ["coefficients.file", "nothing.csv", "no such file"]),
    ({"turbulence": TURBULENCE, "coefficients": {"file": "c.csv", "incidence": "zero"}},
     ["coefficients.incidence must be a number"]),
    ({"turbulence": TURBULENCE, "wind": 3}, ["unknown key 'wind'"]),
])
def test_every_mistake_names_the_file_and_the_key(tmp_path, data, words):
    path = _write(tmp_path, data)
    with pytest.raises(WindDataError) as error:
        read_wind(path)
    message = str(error.value)
    assert str(path) in message and "StaticCoefficients" not in message and "Turbulence:" not in message  # the file's words
    for word in words:
        assert word in message, message


def test_files_that_are_not_wind_files(tmp_path):
    for text, words in (("[1, 2]", "must be a JSON object"), ("{", "not valid JSON"),
                        ('{"turbulence": NaN}', "NaN")):
        path = tmp_path / "w.json"
        path.write_text(text)
        with pytest.raises(FlutterlabError, match=words):
            read_wind(path)
    with pytest.raises(WindDataError, match="cannot read"):
        read_wind(tmp_path / "absent.json")
