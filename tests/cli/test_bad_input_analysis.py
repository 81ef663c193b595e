"""Bad input of ``cablerobots workspace`` and of ``--tension-method`` (workspace, trajectory,
cablar): one line naming the cause, exit code 3, and no output folder (every case is refused
before anything is computed or written)."""

from __future__ import annotations

import pytest

from cablerobots.robot.tension_methods import TENSION_METHODS
from tests.support.cli import BAD_INPUT, assert_one_line_error, cli

WORKSPACE_CASES = {
    # name: (arguments, words the answer must hold)
    "box_min_equals_max": (["--box=0,1,-1,1,2,2"], ["--box", "zmin 2 must be below zmax 2"]),
    "box_min_above_max": (["--box=1,0,-1,1,0,1"], ["xmin 1 must be below xmax 0"]),
    "box_five_numbers": (["--box=0,1,0,1,0"], ["--box", "6 comma-separated numbers", "got 5"]),
    "box_text": (["--box=0,1,0,1,0,top"], ["--box", "6 comma-separated numbers"]),
    "step_zero": (["--step", "0"], ["--step must be > 0 m"]),
    "step_negative": (["--step=-0.1"], ["--step must be > 0 m"]),
    "grid_too_large": (["--step", "1e-4"], ["more than 1e+08", "--force"]),
    "orientation_two_numbers": (["--orientation", "0,0"], ["--orientation", "3 comma-separated numbers", "got 2"]),
    "orientation_four_numbers": (["--orientation", "0,0,0,0"], ["--orientation", "got 4"]),
    "orientation_nan": (["--orientation", "0,nan,0"], ["--orientation", "finite"]),
    "pitch_at_the_singularity": (["--orientation", "0,90,0"], ["pitch strictly between -90 and 90"]),
    "wrench_three_numbers": (["--wrench", "0,0,-147"], ["--wrench", "6 comma-separated numbers", "got 3"]),
    "wrench_with_static": (["--kind", "static", "--wrench", "0,0,-147,0,0,0"], ["--wrench applies to"]),
    "unknown_kind": (["--kind", "reachable"], ["unknown workspace kind 'reachable'", "wrench-closure"]),
    "unknown_method": (["--tension-method", "simplex"], ["unknown tension method 'simplex'", *TENSION_METHODS]),
    "slice_without_value": (["--slice", "x"], ["AXIS=VALUE"]),
    "slice_unknown_axis": (["--slice", "w=1"], ["AXIS=VALUE"]),
    "slice_twice": (["--slice", "x=0.4", "--slice", "x=0.5"], ["slice x given twice"]),
    "unknown_robot": (["--robot", "Nonesuch"], ["no bundled robot 'Nonesuch'"]),
}


@pytest.mark.parametrize("case", sorted(WORKSPACE_CASES))
def test_bad_workspace_input_is_one_line_and_exit_3(tmp_path, capsys, case):
    arguments, words = WORKSPACE_CASES[case]
    robot = [] if "--robot" in arguments else ["--robot", "CABLAR"]
    out = tmp_path / "out"
    code, err = cli(capsys, "workspace", *robot, *arguments, "--out", out)
    assert_one_line_error(code, err, BAD_INPUT, *words)
    assert not out.exists()


@pytest.mark.parametrize("command", [["trajectory", "--robot", "IPAnema2"], ["cablar"]])
def test_unknown_tension_method_of_a_run_names_the_known_ones(tmp_path, capsys, command):
    out = tmp_path / "out"
    code, err = cli(capsys, *command, "--tension-method", "simplex", "--out", out)
    assert_one_line_error(code, err, BAD_INPUT, "unknown tension method 'simplex'", *TENSION_METHODS)
    assert not out.exists()
