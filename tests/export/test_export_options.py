"""Export options: modifiers at export, FMU names, rebuilding only stale FMUs, error
locations inside package directories."""

from __future__ import annotations

import math

import pytest

from cablerobots.errors import InputError, UnsupportedConstructError
from cablerobots.export import export_fmu, export_fmu_report, fmu_name, model_identifier
from cablerobots.fmu import simulate, variables

CHAIN = """
model Chain "n first-order lags in series"
  parameter Integer n = 2;
  parameter Real k = 1;
  Real x[n](each start = 1, each fixed = true);
  output Real y = x[n];
equation
  der(x[1]) = -k*x[1];
  for i in 2:n loop
    der(x[i]) = k*(x[i - 1] - x[i]);
  end for;
  annotation(experiment(StopTime = 1));
end Chain;
"""


@pytest.fixture
def chain(tmp_path):
    source = tmp_path / "src" / "Chain.mo"
    source.parent.mkdir()
    source.write_text(CHAIN)
    return source


def test_identifier_appends_modifiers():
    assert model_identifier("A.B") == "A_B"
    assert fmu_name("A.B", {"nElm": 7, "g": [0, -9.81]}) == "A_B__nElm_7__g_0_9_81.fmu"


def test_structural_modifier_changes_the_model(chain, tmp_path):
    fmu = export_fmu(chain, "Chain", tmp_path / "out", backend="builtin", modifiers={"n": 4})
    assert fmu.name == "Chain__n_4.fmu"
    found = variables(fmu)
    assert "x[4]" in found and "x[5]" not in found
    result = simulate(fmu, "me", stop_time=1.0, relative_tolerance=1e-9)
    # four equal lags from x = 1: x4 = e^-t (1 + t + t^2/2 + t^3/6) with all starting at 1

    expected = math.exp(-1) * (1 + 1 + 1 / 2 + 1 / 6)
    assert result["y"].iloc[-1] == pytest.approx(expected, rel=1e-6)


def test_real_modifier_becomes_the_parameter_default(chain, tmp_path):
    fmu = export_fmu(chain, "Chain", tmp_path / "out", backend="builtin", modifiers={"k": 2.5})
    assert variables(fmu)["k"].start == pytest.approx(2.5)


@pytest.mark.parametrize("modifiers, message", [
    ({"n; end": 1}, "not a Modelica component name"),
    ({"k": float("nan")}, "not finite"),
    ({"k": "text"}, "not a number"),
])
def test_bad_modifiers_are_refused(chain, tmp_path, modifiers, message):
    with pytest.raises(InputError, match=message):
        export_fmu(chain, "Chain", tmp_path / "out", backend="builtin", modifiers=modifiers)


def test_an_up_to_date_fmu_is_kept_and_a_stale_one_rebuilt(chain, tmp_path, no_fmu_cache):
    out = tmp_path / "out"
    first = export_fmu_report(chain, "Chain", out, backend="builtin", force=False)
    again = export_fmu_report(chain, "Chain", out, backend="builtin", force=False)
    assert first.rebuilt and not again.rebuilt
    chain.write_text(CHAIN.replace("parameter Real k = 1;", "parameter Real k = 3;"))
    changed = export_fmu_report(chain, "Chain", out, backend="builtin", force=False)
    assert changed.rebuilt
    assert variables(changed.fmu)["k"].start == pytest.approx(3.0)


def test_errors_in_a_package_name_the_right_file_and_line(tmp_path):
    package = tmp_path / "Pkg"
    package.mkdir()
    (package / "package.mo").write_text("within;\npackage Pkg\nend Pkg;\n")
    (package / "package.order").write_text("Good\nBad\n")
    (package / "Good.mo").write_text(
        "within Pkg;\nmodel Good\n  Real x(start = 1, fixed = true);\nequation\n  der(x) = -x;\nend Good;\n")
    (package / "Bad.mo").write_text(
        "within Pkg;\nmodel Bad\n  Good g;\n  Real y;\n  Real z;\nequation\n  y = sin(time);\n"
        "  z = delay(y, 0.1);\nend Bad;\n")
    with pytest.raises(UnsupportedConstructError, match=r"Bad\.mo:\d+"):
        export_fmu(package, "Pkg.Bad", tmp_path / "out", backend="builtin")
    good = export_fmu(package, "Pkg.Good", tmp_path / "out", backend="builtin")
    assert good.name == "Pkg_Good.fmu"


LOOPS = """
model Loops "for-equations with several equations over many iterations"
  parameter Integer n = 6;
  parameter Real k = 2;
  Real x[n](each start = 1, each fixed = true);
  Real y[n](each start = 0, each fixed = true);
  Real z[n](each start = 1, each fixed = true);
equation
  der(x[1]) = -x[1];
  der(y[1]) = 1;
  der(z[1]) = -k*z[1];
  for i in 2:n loop
    der(x[i]) = -i*x[i];
    der(y[i]) = y[i - 1];
    der(z[i]) = k*(z[i - 1] - z[i]);
  end for;
end Loops;
"""


def test_for_equation_iterations_rumoca_leaves_unmaterialised(tmp_path):
    """rumoca 0.9.13 writes the interior iterations of such loops as `der(x[i]) - 0.0` and
    keeps a template; every iteration must follow the loop body."""

    source = tmp_path / "src" / "Loops.mo"
    source.parent.mkdir()
    source.write_text(LOOPS)
    fmu = export_fmu(source, "Loops", tmp_path / "out", backend="builtin")
    names = [f"x[{i}]" for i in range(1, 7)] + [f"y[{i}]" for i in range(1, 7)] + ["z[6]"]
    final = simulate(fmu, "me", stop_time=1.0, outputs=names, relative_tolerance=1e-10).iloc[-1]
    for i in range(1, 7):
        assert final[f"x[{i}]"] == pytest.approx(math.exp(-i), rel=1e-6)
        assert final[f"y[{i}]"] == pytest.approx(1 / math.factorial(i), rel=1e-6)  # y_i = t^i / i!
    # z: a chain of six equal lags of rate k from z = 1 everywhere: z6 = e^-kt sum_{j<6} (kt)^j / j!
    expected = math.exp(-2) * sum(2 ** j / math.factorial(j) for j in range(6))
    assert final["z[6]"] == pytest.approx(expected, rel=1e-6)
