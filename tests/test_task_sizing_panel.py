"""Notebook 10's panel: an imported arm on a task, re-sized and re-checked as the payload and the speed change.

The joint torques the panel checks are compared with pinocchio's rnea on the same URDF (the
payload appended at the tip link, the task's rates scaled by the speed factor).
"""

from types import SimpleNamespace

import numpy as np
from test_size_urdf import pinocchio_peaks
from test_urdf_pinocchio import CASES, ROBOTS

from ledlib.ui.task_sizing_panel import limit_shares_figure, task_sizing_inputs, task_sizing_panel, task_sizing_response

FILE, TIP = CASES["so101"]
SO101, TASK = ROBOTS / FILE, "data/tasks/so101_pick_and_place.toml"


def test_the_panel_follows_the_payload_and_the_speed_as_pinocchio_does():
    panel = task_sizing_panel(SO101, TASK, tip=TIP, max_payload_kg=1.0)
    assert panel.result.error is None and sorted(panel.controls) == ["payload_kg", "speed"]
    motion = task_sizing_inputs(SO101, TASK, tip=TIP)[2]
    for payload_kg, speed in ((0.0, 1.0), (0.6, 1.0), (0.6, 2.5)):
        panel.controls["payload_kg"].value = payload_kg
        panel.controls["speed"].value = speed
        scaled = SimpleNamespace(q=motion.q, qd=motion.qd * speed, qdd=motion.qdd * speed**2)
        np.testing.assert_allclose(panel.result.check.peak_effort, pinocchio_peaks(SO101, TIP, scaled, payload_kg),
                                   rtol=1e-9)
        np.testing.assert_allclose(panel.result.check.peak_speed, np.abs(motion.qd).max(axis=0) * speed, rtol=1e-12)
        assert panel.result.result.requirements.duration_s == motion.t_s[-1] / speed
        bars = [bar.get_width() for bar in panel.figures[0].axes[0].patches]
        np.testing.assert_allclose(bars[:5], 100 * panel.result.check.peak_effort / 10.0)   # the URDF's 10 N·m
        assert f"payload {payload_kg:g} kg" in panel.text and panel.result.result.feasible
    assert len(panel.figures) == 1 and panel.figures[0] is limit_shares_figure(panel.result.check, panel.figures[0])


def test_the_inputs_are_read_again_after_an_edit_of_the_task_file(tmp_path):
    task = tmp_path / "task.toml"
    text = ('space = "joint"\n[time_law]\nkind = "quintic"\nmax_speed_rad_s = 1.0\nmax_acceleration_rad_s2 = 2.0\n'
            'min_segment_s = 0.5\nrate_hz = 100\n[[waypoints]]\nq = [0, 0, 0, 0, 0]\ndwell_s = 0.5\n'
            '[[waypoints]]\nq = [0.5, 0.5, 0, 0, 0]\n')
    task.write_text(text)
    before = task_sizing_response(0.2, 1.0, robot_file=SO101, task_file=task, tip=TIP)
    task.write_text(text.replace("dwell_s = 0.5", "dwell_s = 2.5"))
    after = task_sizing_response(0.2, 1.0, robot_file=SO101, task_file=task, tip=TIP)
    assert round(after.result.requirements.duration_s - before.result.requirements.duration_s, 9) == 2.0


def test_a_task_out_of_reach_is_said_in_one_line_and_draws_nothing(tmp_path):
    task = tmp_path / "far.toml"
    task.write_text(open(TASK).read().replace("xyz_m = [0.22, -0.10, 0.02]", "xyz_m = [2.0, 0.0, 0.0]"))
    panel = task_sizing_panel(SO101, task, tip=TIP)
    assert panel.result.error is not None and "\n" not in panel.result.error and "'pick'" in panel.result.error
    assert panel.text.startswith("cannot size: ") and panel.figures == []
