"""``python -m ledlib design``'s cluster, duty-cycle and report options: a two-worker LocalCluster finds the
serial design with the same counts, the cases written as trajectory CSVs give the cases' design, a Cartesian
task is solved on every length, the report holds every margin and draws the design to scale."""

import argparse
import csv
import io
import re

import numpy as np
import pytest
from test_design_command import SPACE  # the small space with a belt: 8 designs

from ledlib.cli import main

TASK = """name = "a reach"
space = "cartesian"
seed_q = [0.3, 0.4, 0.5, -0.6]
[time_law]
kind = "quintic"
max_speed_m_s = 0.3
max_acceleration_m_s2 = 1.0
min_segment_s = 0.4
rate_hz = 50
[[waypoints]]
xyz_m = [0.45, 0.10, 0.30]
[[waypoints]]
xyz_m = [0.40, -0.15, 0.25]
dwell_s = 0.3
[[waypoints]]
xyz_m = [0.45, 0.10, 0.30]
"""


def _design(capsys, *argv):
    status = main(["design", "--max-deflection-mm", "4", *argv])
    return status, capsys.readouterr().out


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("options")
    (folder / "space.toml").write_text(SPACE)
    return folder


@pytest.fixture(scope="module")
def serial(folder):
    """The small space designed in this process (the reference of the cluster and trajectory runs)."""
    with pytest.MonkeyPatch.context() as mp:
        out = io.StringIO()
        mp.setattr("sys.stdout", out)
        assert main(["design", "--max-deflection-mm", "4", "--space", str(folder / "space.toml"), "--csv",
                     str(folder / "serial.csv"), "--report", str(folder / "serial.html")]) == 0
    return out.getvalue(), (folder / "serial.csv").read_text()


def _counts(text):
    """The first line's counts without the wall time."""
    return re.sub(r" in [0-9.]+ s$", "", text.splitlines()[0])


def test_a_two_worker_local_cluster_gives_the_serial_design_objective_and_counts(folder, serial, capsys):
    status, out = _design(capsys, "--space", str(folder / "space.toml"), "--workers", "2", "--csv",
                          str(folder / "cluster.csv"))
    assert status == 0
    assert out.startswith("Dask dashboard: http")
    text, rows = serial
    assert (folder / "cluster.csv").read_text() == rows
    assert _counts(out.split("\n", 1)[1]) == _counts(text)
    designs, evaluated, pruned = map(int, re.search(r"(\d+) designs, (\d+) evaluated, (\d+) pruned", text).groups())
    assert designs == 8 and evaluated + pruned == 8


def test_a_running_scheduler_gives_the_serial_design(folder, serial, capsys):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0") as cluster:
        status, out = _design(capsys, "--space", str(folder / "space.toml"), "--scheduler", cluster.scheduler_address,
                              "--csv", str(folder / "scheduler.csv"))
    assert status == 0 and out.startswith("Dask dashboard: http")
    assert (folder / "scheduler.csv").read_text() == serial[1]


def _write_cycle(path, cycle):
    n = cycle.q.shape[1]
    header = ["t_s", *(f"{k}{j}" for k in ("q", "qd", "qdd") for j in range(1, n + 1)),
              *(f"joint{j + 1}_locked" for j in range(n) if cycle.holding[:, j].any())]
    values = np.column_stack([cycle.t_s, cycle.q, cycle.qd, cycle.qdd,
                              *(cycle.holding[:, j] for j in range(n) if cycle.holding[:, j].any())])
    path.write_text(",".join(header) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in values))


def test_the_cases_as_trajectory_csvs_give_the_cases_design(folder, serial, capsys):
    from ledlib.sizing import case_trajectories, load_structure

    files = []
    for k, cycle in enumerate(case_trajectories(load_structure().robot), 1):
        files += ["--trajectory", str(folder / f"case{k}.csv")]
        _write_cycle(folder / f"case{k}.csv", cycle)
    status, out = _design(capsys, "--space", str(folder / "space.toml"), *files, "--csv", str(folder / "traj.csv"))
    assert status == 0 and "reach margin inf m" in out       # the cycles' own reach: not the workcell's points
    assert (folder / "traj.csv").read_text() == serial[1]


def test_a_cartesian_task_is_solved_on_every_length_of_the_space(folder, capsys):
    from ledlib.design.command import _duty_cycles
    from ledlib.design.problem import design_problem
    from ledlib.design.space import space_from_dict
    from ledlib.files import read_toml
    from ledlib.sizing import load_structure
    from ledlib.workcell.task import load_task, task_motion

    (folder / "task.toml").write_text(TASK)
    (folder / "lengths.toml").write_text(SPACE.replace('"SHS 60x60x3 EN 10219"]\n', '"SHS 60x60x3 EN 10219"]\n'
                                                       'length_m = [0.35, 0.45]\nlength_step_m = 0.05\n', 1))
    structure = load_structure()
    space = space_from_dict(read_toml(folder / "lengths.toml")[0]["design"], structure)
    cycles = _duty_cycles(argparse.Namespace(task=str(folder / "task.toml"), trajectory=None), structure)
    problem = design_problem(structure, space, duty_cycles=cycles)
    qs = []
    for index, geometry in problem.geometry.items():   # each length's arm solved by the IK on its own
        lengths = [space.lengths_m[i][k] for i, k in enumerate(index)]
        again = task_motion(load_task(folder / "task.toml"), structure.with_lengths(lengths).robot)
        np.testing.assert_array_equal(geometry.trajectories[0].q, again.q)
        qs.append(again.q)
    assert len(qs) == 3 and not np.allclose(qs[0], qs[2])
    status, out = _design(capsys, "--space", str(folder / "lengths.toml"), "--task", str(folder / "task.toml"),
                          "--csv", str(folder / "task.csv"))
    assert status == 0 and "24 designs" in out and "against a reach" in out
    rows = list(csv.DictReader(io.StringIO((folder / "task.csv").read_text())))
    assert float(rows[1]["length_m"]) in space.lengths_m[1]
    far = TASK.replace("[0.40, -0.15, 0.25]", "[1.40, -0.15, 0.25]")       # out of every length's reach
    (folder / "far.toml").write_text(far)
    assert main(["design", "--space", str(folder / "lengths.toml"), "--task", str(folder / "far.toml")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: --task: on no length of the space: ") and "\n" not in err


@pytest.mark.parametrize("argv, message", [
    (["--task", "t.toml", "--trajectory", "a.csv"], "--task and --trajectory: give the duty cycle one way"),
    (["--trajectory", "/no/such/cycle.csv"], "--trajectory /no/such/cycle.csv: file not found"),
    (["--task", "/no/such/task.toml"], "--task /no/such/task.toml: file not found"),
    (["--task", "data/tasks/ur5_pick_and_place.toml", "--workcell", "x.toml"], "--workcell is for the paper's"),
    (["--workers", "0"], "workers: 0 must be a whole number from 1 to"),
    (["--scheduler", "http://host:8786"], "scheduler: 'http://host:8786' is not a Dask scheduler address"),
    (["--workers", "2", "--scheduler", "tcp://a:1"], "or scheduler (a running one), not both"),
    (["--report", "data/report.html"], "is inside the project's data folder"),
    (["--task", "data/tasks/ur5_pick_and_place.toml"], "ur5_pick_and_place.toml: field 'seed_q': 6 values for a "
     "robot of 4 joints"),
])
def test_bad_combinations_are_one_line_errors(argv, message, capsys):
    assert main(["design", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err


def test_a_wrong_trajectory_file_is_one_line_naming_it(folder, capsys):
    (folder / "two.csv").write_text("t_s,q1,q2\n0,0,0\n1,0,0\n")
    assert main(["design", "--space", str(folder / "space.toml"), "--trajectory", str(folder / "two.csv")]) == 2
    err = capsys.readouterr().err.strip()
    assert "two.csv: missing columns q3, q4" in err and "\n" not in err


def test_the_report_holds_every_margin_the_counts_and_the_drawing(serial, folder):
    page = (folder / "serial.html").read_text()
    rows = list(csv.DictReader(io.StringIO(serial[1])))
    assert page.startswith("<!DOCTYPE html>") and "<script" not in page and 'src="http' not in page
    assert page.count("<img") == 1 + 0                 # the design drawn (no front given)
    for name in ("margin_yield", "margin_shear", "margin_wall", "tool deflection", "lowest natural frequency",
                 "reach", "Every check", "The mass loop", "sha256"):
        assert name in page
    for row in rows:
        assert (row["gear"] or row["section"]) in page
    boxes, diving = re.search(r"(\d+) boxes \(\+(\d+) diving\)", serial[0]).groups()
    cells = re.sub(r"\s+", "", page)   # designs, evaluated, pruned, boxes, boxes diving
    assert f"<td>8</td><td>0</td><td>8</td><td>{boxes}</td><td>{diving}</td>" in cells


def test_the_report_tables_and_draws_a_front_given_and_escapes_the_space_name(tmp_path):
    from ledlib.design.problem import design_problem
    from ledlib.design.report import design_report
    from ledlib.design.solve import solve
    from ledlib.design.space import space_from_dict
    from ledlib.files import read_toml
    from ledlib.sizing import load_catalog, load_structure
    from ledlib.ui.design_figures import design_figures

    (tmp_path / "s<b>x.toml").write_text(SPACE)
    structure = load_structure()
    space = space_from_dict(read_toml(tmp_path / "s<b>x.toml")[0]["design"], structure, str(tmp_path / "s<b>x.toml"))
    problem = design_problem(structure, space, max_deflection_m=4e-3)
    found = solve(problem)
    front = [{"point": 1, "moving_mass_kg": 7.1283, "tool_deflection_m": 0.002595},   # front_rows' keys
             {"point": 2, "moving_mass_kg": 7.5, "tool_deflection_m": 0.0019}]
    page = design_report(problem, found, load_catalog(), {"robot": "<i>arm</i>"}, design_figures, front)
    assert page.count("<img") == 2 and "Pareto front" in page and "<td>0.0019</td>" in page
    assert "<b>x" not in page and "&lt;b&gt;x" in page and "<i>arm" not in page


def test_the_drawing_is_to_scale():
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    from ledlib.viz.design import plot_design

    drawing = {"lengths_m": [0.4, 0.45, 0.3, 0.15], "outer_m": [0.08, 0.06, 0.05, 0.04],
               "labels": ["cfrp $x$, box", "b", "c", "d"], "placements": ["joint", "joint", "base", "base"]}
    fig = Figure()
    ax = fig.subplots()
    artists = plot_design(ax, drawing)
    tubes = [a for a in artists if isinstance(a, Rectangle) and a.get_facecolor()[:3] == pytest.approx(
        (0xb8 / 255, 0xc8 / 255, 0xd8 / 255))]
    assert [t.get_height() for t in tubes[:1]] + [t.get_width() for t in tubes[1:]] == drawing["lengths_m"]
    assert [t.get_width() for t in tubes[:1]] + [t.get_height() for t in tubes[1:]] == drawing["outer_m"]
    assert tubes[-1].get_x() + tubes[-1].get_width() == pytest.approx(0.9)    # stretched out: 0.45 + 0.3 + 0.15
    assert ax.get_aspect() == 1.0
    belts = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
    assert len(belts) == 2 and [b.get_xdata()[1] for b in belts] == pytest.approx([0.45, 0.75])  # to joints 3, 4
    fig.canvas.draw()
    assert any("cfrp $x$" in t.get_text().replace("\\$", "$") for t in ax.texts)
