"""The sweep spec, its sampling and its sensitivity numbers (``cablerobots sweep``), without FMUs:
bad specs are one-line InputErrors (exit code 3); the samples have the defining properties of
a grid, a Latin hypercube and Monte Carlo; the effects recover a known linear function."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cablerobots.cli import main
from cablerobots.errors import InputError
from cablerobots.sweep.adapters import make_adapter
from cablerobots.sweep.analysis import sensitivity
from cablerobots.sweep.sampling import sample_runs
from cablerobots.sweep.spec import load_spec
from tests.support.paths import REPO_ROOT

EXAMPLES = REPO_ROOT / "examples" / "sweeps"

GOOD = """
study = "sag"
method = "lhs"
samples = 10
seed = 1
[parameters]
E = [109e9, 132e9]
nElm = { values = [5, 10] }
[metrics]
keep = ["max_abs_error_mm", "rms_error_mm"]
"""


def _spec(tmp_path: Path, text: str):
    path = tmp_path / "spec.toml"
    path.write_text(text)
    return load_spec(path)


@pytest.mark.parametrize(("text", "words"), [
    (GOOD.replace('seed = 1', 'seed = 1\nsampels = 3'), "unknown key 'sampels'"),
    (GOOD.replace("[109e9, 132e9]", "[132e9, 109e9]"), "empty range"),
    (GOOD.replace("[109e9, 132e9]", "[109e9, 109e9]"), "empty range"),
    (GOOD.replace("{ values = [5, 10] }", "{ values = [] }"), "empty list"),
    (GOOD.replace("samples = 10", "samples = 0"), "samples must be an integer of at least 1"),
    (GOOD.replace("samples = 10", "samples = -5"), "samples must be an integer of at least 1"),
    (GOOD.replace("samples = 10", "samples = 2.5"), "samples must be an integer"),
    (GOOD.replace('study = "sag"', 'study = "sagg"'), "study must be one of"),
    (GOOD.replace('method = "lhs"', 'method = "sobol"'), "method must be one of"),
    (GOOD.replace("seed = 1\n", ""), "needs seed"),
    (GOOD.replace("[109e9, 132e9]", "{ min = 109e9, maks = 132e9 }"), "unknown field 'maks'"),
    (GOOD.replace("[109e9, 132e9]", "[1, 2, 3]"), "a range is [min, max]"),
    (GOOD.replace("[109e9, 132e9]", "{ min = -1.0, max = 2.0, scale = 'log' }"), "log scale needs min > 0"),
    (GOOD.replace("[109e9, 132e9]", "[109e9, nan]"), "finite number"),
    (GOOD.replace("{ values = [5, 10] }", "{ values = [5, 'ten'] }"), "all numbers or all names"),
    (GOOD.replace("{ values = [5, 10] }", "{ values = ['paper', ''] }"), "an empty name"),
    (GOOD.replace('method = "lhs"', 'method = "grid"').replace("samples = 10\n", ""), "a grid takes lists"),
    (GOOD.replace('method = "lhs"', 'method = "grid"'), "samples does not apply"),
    (GOOD.replace('"rms_error_mm"', '"E"'), "both a parameter and a metric"),
    ("study = 'sag'\nmethod = 'lhs'\nsamples = 3\nseed = 1\n", "[parameters] is missing"),
    ("study = 'sag'\nmethod = [", "not valid TOML"),
])
def test_bad_spec_is_one_line_input_error(tmp_path, text, words):
    with pytest.raises(InputError) as raised:
        _spec(tmp_path, text)
    message = str(raised.value)
    assert words in message and "\n" not in message
    assert message.startswith("spec.toml")


@pytest.mark.parametrize(("change", "words"), [
    (('seed = 1', 'seed = 1\nsampels = 3'), "unknown key 'sampels'"),
    (("[109e9, 132e9]", "[132e9, 109e9]"), "empty range"),
    (("samples = 10", "samples = 0"), "samples must be an integer of at least 1"),
    (('"rms_error_mm"', '"rms_err_mm"'), "metric 'rms_err_mm' is not one the sag study gives"),
    (("E = [109e9, 132e9]", "nElm = [1, 5]\nE = [109e9, 132e9]"), "nElm is structural"),
    (('seed = 1', 'seed = 1\n[options]\nlengths = [1.0]'), "not a length of Table 6"),
    (('seed = 1', 'seed = 1\n[options]\nlenghts = [0.9]'), "unknown option 'lenghts'"),
    (('study = "sag"', 'study = "trajectory"'), "the trajectory study needs options.robot"),
    (("E = [109e9, 132e9]", "stiffnessRule = { values = [1, 2] }\nE = [109e9, 132e9]"),
     "stiffnessRule is 'paper' or 'series' (CableRobots.Types.StiffnessRule), got 1"),
    (("E = [109e9, 132e9]", "E = { values = ['high', 'low'] }"), "parameter E takes numbers"),
])
def test_cli_bad_spec_exit_code_3_one_line(tmp_path, capsys, change, words):
    """Checked before any FMU is built: the same line whatever the machine has built."""
    spec = tmp_path / "bad.toml"
    text = GOOD.replace("nElm = { values = [5, 10] }\n", "")
    assert change[0] in text
    spec.write_text(text.replace(*change))
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3
    assert len(err) == 1 and err[0].startswith("error: bad.toml") and words in err[0], err


def test_grid_is_every_combination_first_parameter_slowest(tmp_path):
    spec = _spec(tmp_path, """
study = "sag"
method = "grid"
levels = 3
[parameters]
E = [100e9, 130e9]
nElm = { values = [1, 5] }
cRot = { min = 1.0, max = 100.0, scale = "log" }
""")
    runs = sample_runs(spec)
    expected = list(itertools.product([100e9, 115e9, 130e9], [1, 5], [1.0, 10.0, 100.0]))
    assert len(runs) == 18 and list(runs["run"]) == list(range(18))
    np.testing.assert_allclose(runs[["E", "nElm", "cRot"]].to_numpy(float), np.array(expected), rtol=1e-12)
    assert runs["nElm"].dtype == np.int64  # integers stay integers: a structural value, not 5.0


def test_latin_hypercube_has_one_run_in_each_stratum_of_each_range(tmp_path):
    """The defining property: each parameter's range cut into n equal strata, one run in each."""
    spec = _spec(tmp_path, GOOD.replace("samples = 10", "samples = 50")
                 .replace("nElm = { values = [5, 10] }", "cRot = { min = 0.1, max = 10.0, scale = 'log' }"))
    runs = sample_runs(spec)
    e = (runs["E"].to_numpy() - 109e9) / (132e9 - 109e9)
    c = np.log(runs["cRot"].to_numpy() / 0.1) / np.log(100.0)
    for u in (e, c):
        assert sorted(np.floor(u * 50).astype(int)) == list(range(50))
    assert sample_runs(spec).equals(runs)  # the same seed, the same runs: what resuming relies on
    other = _spec(tmp_path, GOOD.replace("samples = 10", "samples = 50").replace("seed = 1", "seed = 2")
                  .replace("nElm = { values = [5, 10] }", "cRot = { min = 0.1, max = 10.0, scale = 'log' }"))
    assert not np.allclose(sample_runs(other)["E"], runs["E"])


def test_latin_hypercube_takes_each_listed_value_equally_often(tmp_path):
    runs = sample_runs(_spec(tmp_path, GOOD))
    assert sorted(runs["nElm"].value_counts().to_dict().items()) == [(5, 5), (10, 5)]


def test_montecarlo_is_numpy_uniform_draws_of_the_seed(tmp_path):
    spec = _spec(tmp_path, GOOD.replace('"lhs"', '"montecarlo"').replace("seed = 1", "seed = 7"))
    runs = sample_runs(spec)
    u = np.random.default_rng(7).random((10, 2))
    np.testing.assert_allclose(runs["E"], 109e9 + 23e9 * u[:, 0], rtol=1e-15)
    np.testing.assert_array_equal(runs["nElm"], np.where(u[:, 1] < 0.5, 5, 10))


def test_sensitivity_recovers_the_effects_of_a_known_linear_function(tmp_path):
    """y = 3 a - 2 b (+ nothing of c): the effect across a's range [0, 2] is +6, across b's
    [1, 4] -6, c's 0; the standardised coefficients are 3 std(a)/std(y) and -2 std(b)/std(y)."""
    spec = _spec(tmp_path, """
study = "sag"
method = "lhs"
samples = 40
seed = 3
[parameters]
a = [0.0, 2.0]
b = [1.0, 4.0]
c = { values = [1, 2, 3, 4] }
""")
    runs = sample_runs(spec)
    runs["y"] = 3 * runs["a"] - 2 * runs["b"]
    found = sensitivity(runs, spec.parameters, "y")
    effects = {n: found["parameters"][n]["effect"] for n in "abc"}
    assert effects["a"] == pytest.approx(6.0, rel=1e-9)
    assert effects["b"] == pytest.approx(-6.0, rel=1e-9)
    assert abs(effects["c"]) < 1e-9
    assert found["r2"] == pytest.approx(1.0, abs=1e-12)
    std_y = runs["y"].std(ddof=0)
    assert found["parameters"]["a"]["src"] == pytest.approx(3 * runs["a"].std(ddof=0) / std_y, rel=1e-9)
    assert found["ranking"][-1] == "c"
    assert found["parameters"]["a"]["spearman"] > 0 > found["parameters"]["b"]["spearman"]


def test_a_list_of_names_is_sampled_as_names_and_its_effect_is_first_to_second(tmp_path):
    """y = a + 2 (series) - 0.5 (tension 'high'): across the names the effect is the change from
    the first name to the second, +2 and -0.5, besides a's +1 across [0, 1]."""
    spec = _spec(tmp_path, """
study = "sag"
method = "lhs"
samples = 20
seed = 5
[parameters]
a = [0.0, 1.0]
stiffnessRule = { values = ["paper", "series"] }
level = { values = ["low", "high"] }
""")
    runs = sample_runs(spec)
    assert sorted(runs["stiffnessRule"].value_counts().items()) == [("paper", 10), ("series", 10)]
    runs["y"] = runs["a"] + 2.0 * (runs["stiffnessRule"] == "series") - 0.5 * (runs["level"] == "high")
    found = sensitivity(runs, spec.parameters, "y")["parameters"]
    assert found["stiffnessRule"]["effect"] == pytest.approx(2.0, rel=1e-9)
    assert found["level"]["effect"] == pytest.approx(-0.5, rel=1e-9)
    assert found["a"]["effect"] == pytest.approx(1.0, rel=1e-9)


def test_sensitivity_of_a_log_range_is_per_its_logarithm(tmp_path):
    """y = 5 ln(k) over k in [1, e^2] (log scale): the effect across the range is 5 * 2 = 10."""
    spec = _spec(tmp_path, f"""
study = "sag"
method = "lhs"
samples = 12
seed = 4
[parameters]
k = {{ min = 1.0, max = {float(np.exp(2.0))!r}, scale = "log" }}
""")
    runs = sample_runs(spec)
    runs["y"] = 5 * np.log(runs["k"])
    assert sensitivity(runs, spec.parameters, "y")["parameters"]["k"]["effect"] == pytest.approx(10.0, rel=1e-9)


def test_every_example_spec_is_a_valid_spec():
    specs = sorted(EXAMPLES.glob("*.toml"))
    assert len(specs) >= 3
    for path in specs:
        spec = load_spec(path)
        assert isinstance(sample_runs(spec), pd.DataFrame)
        make_adapter(spec.study, spec.options, path.name, path.parent)  # its options: the robot, the files


def test_malformed_dask_address_is_bad_input_exit_code_3(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text(GOOD.replace("nElm = { values = [5, 10] }\n", ""))
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--quiet", "--dask", "scheduler-without-port"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and "not a Dask scheduler address" in err[0], err


def test_workers_with_dask_is_a_bad_command_line_exit_code_2(tmp_path, capsys):
    """The cluster's workers run the runs: --workers would be ignored, so it is refused."""
    spec = tmp_path / "spec.toml"
    spec.write_text(GOOD)
    code = main(["sweep", str(spec), "--workers", "2", "--dask", "tcp://127.0.0.1:8786"])
    assert code == 2 and "not allowed with argument" in capsys.readouterr().err


@pytest.mark.parametrize(("options", "words"), [
    ('robot = "CoGiRoo"', "CoGiRoo"),
    ('robot = "missing.toml"', "missing.toml: cannot read the robot file"),
    ('robot = "CoGiRo"\ntrajectory = "missing.csv"', "missing.csv"),
    ('robot = "CoGiRo"\nmode = "cosim"\nstop_time = 1.0', "stop_time does not apply to mode = 'cosim'"),
])
def test_trajectory_study_bad_robot_or_trajectory_is_exit_code_3(tmp_path, capsys, options, words):
    """The robot file and the trajectory are read when the spec is, before any FMU is built."""
    spec = tmp_path / "bad.toml"
    spec.write_text(f'study = "trajectory"\nmethod = "grid"\n[options]\n{options}\n'
                    "[parameters]\nE = { values = [109e9, 125e9] }\n")
    code = main(["sweep", str(spec), "--out", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1 and words in err[0], err
