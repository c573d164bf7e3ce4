"""ledlib.sizing requirements against hand-computed duty cycles, and the derivatives of sampled q."""

import numpy as np
import pytest

from ledlib import LedlibError
from ledlib.cases import build_case, write_csv
from ledlib.sizing import Trajectory, cube_mean_torque, joint_rates, joint_requirements, read_trajectory_csv
from ledlib.sizing.duty import FIGURES, average_speed, envelope, rms, time_weights, transmitted_torque
from ledlib.sizing.trajectory import trajectory_from_case


def cycle(t, q, qd, qdd=None):
    t = np.asarray(t, float)
    column = lambda x: np.asarray(x, float).reshape(len(t), -1)  # noqa: E731
    qdd = np.zeros_like(column(q)) if qdd is None else column(qdd)
    return Trajectory("test", t, column(q), column(qd), qdd, np.zeros(column(q).shape, dtype=bool))


def test_constant_torque_and_speed():
    t = np.linspace(0.0, 2.0, 201)
    r = joint_requirements(cycle(t, 3 * t, 3 + 0 * t), 12 + 0 * t[:, None])
    assert r.peak_torque_Nm[0] == 12 and r.rms_torque_Nm[0] == pytest.approx(12, rel=1e-14)
    assert r.average_torque_Nm[0] == pytest.approx(12, rel=1e-14)
    assert r.peak_speed_rad_s[0] == 3 and r.average_speed_rad_s[0] == pytest.approx(3, rel=1e-14)
    assert r.peak_power_W[0] == 36 and r.regenerated_energy_J[0] == 0 and r.duration_s == 2.0


def test_braking_against_the_motion_is_regenerated():
    """−12 N·m while turning at +3 rad/s for 2 s: the load drives the joint, 72 J come back."""
    t = np.linspace(0.0, 2.0, 201)
    r = joint_requirements(cycle(t, 3 * t, 3 + 0 * t), -12 + 0 * t[:, None])
    assert r.regenerated_energy_J[0] == pytest.approx(72.0, rel=1e-14)
    assert r.peak_power_W[0] == 36


def test_a_sine_by_hand():
    """T = A sin ωt, q̇ = B cos ωt over one period.

    RMS = A/√2; peak |T q̇| = AB/2; regenerated ∫max(0, −T q̇) dt = AB/ω; mean |q̇| = 2B/π;
    the speed-weighted cube mean is A (∫|cos||sin|³ / ∫|cos|)^(1/3) = A (1/4)^(1/3).
    """
    A, B, w = 20.0, 1.5, 2.0
    t = np.linspace(0.0, 2 * np.pi / w, 40_001)
    r = joint_requirements(cycle(t, B / w * np.sin(w * t), B * np.cos(w * t)), (A * np.sin(w * t))[:, None])
    assert r.peak_torque_Nm[0] == pytest.approx(A, rel=1e-12)
    assert r.rms_torque_Nm[0] == pytest.approx(A / np.sqrt(2), rel=1e-12)  # trapezoid rule: exact on a period
    assert r.peak_power_W[0] == pytest.approx(A * B / 2, rel=1e-9)
    h = t[1] - t[0]
    # |cos| and max(0, ·) have kinks, where the trapezoid rule is first-order in h per kink
    assert r.regenerated_energy_J[0] == pytest.approx(A * B / w, abs=A * B * h**2 * 10)
    assert r.average_speed_rad_s[0] == pytest.approx(2 * B / np.pi, abs=B * h**2 * 10)
    assert r.average_torque_Nm[0] == pytest.approx(A * 0.25 ** (1 / 3), rel=h**2 * 10)


def test_the_worked_average_torque_example_of_the_reference():
    """Honpine's cycle (actuator_selection_procedure.md §2): T_av = 89.4 N·m, n_av = 17.6 rpm."""
    T, n, t = [150, 82, 130, 0], [10, 20, 10, 0], [0.2, 3, 0.3, 0.2]
    expected = ((10 * 0.2 * 150**3 + 20 * 3 * 82**3 + 10 * 0.3 * 130**3) / 65) ** (1 / 3)
    assert cube_mean_torque(T, n, t) == pytest.approx(expected, rel=1e-15)
    assert round(float(cube_mean_torque(T, n, t)), 1) == 89.4
    assert round(float(average_speed(n, t)), 1) == 17.6 and average_speed(n, t) == pytest.approx(65 / 3.7)
    assert cube_mean_torque([5.0], [0.0], [3.0]) == 0.0  # never moves: nothing to average


def test_the_same_cycle_sampled_gives_the_same_cube_mean():
    """The phases as piecewise-constant samples: the trajectory formula is eq. 30.2 with sample weights."""
    T, n, durations = [150.0, 82.0, 130.0, 0.0], [10.0, 20.0, 10.0, 0.0], [0.2, 3.0, 0.3, 0.2]
    per = 1000
    torque = np.concatenate([np.full(per, x) for x in T])
    speed = np.concatenate([np.full(per, x) for x in n]) * 2 * np.pi / 60
    dt = np.concatenate([np.full(per, d / per) for d in durations])
    assert cube_mean_torque(torque, speed, dt) == pytest.approx(cube_mean_torque(T, n, durations), rel=1e-12)


def test_envelope_takes_the_worst_of_each_figure():
    t = np.linspace(0.0, 1.0, 11)
    a = joint_requirements(cycle(t, t, 1 + 0 * t), 4 + 0 * t[:, None])
    b = joint_requirements(cycle(t, 2 * t, 2 + 0 * t), -3 + 0 * t[:, None])
    both = envelope([a, b])
    for name in FIGURES[:-1]:
        assert getattr(both, name)[0] == max(getattr(a, name)[0], getattr(b, name)[0])


def test_variants_broadcast():
    t = np.linspace(0.0, 1.0, 11)
    torque = np.stack([np.full((11, 1), 2.0), np.full((11, 1), 5.0)])
    r = joint_requirements(cycle(t, t, 1 + 0 * t), torque)
    assert r.peak_torque_Nm.tolist() == [[2.0], [5.0]]


def test_transmission_divides_when_driving_and_multiplies_when_driven():
    T = np.array([[10.0], [10.0], [-10.0]])
    qd = np.array([[1.0], [-1.0], [-1.0]])
    assert transmitted_torque(T, qd, [0.8]).ravel().tolist() == [12.5, 8.0, -12.5]


def test_time_weights_and_rms_on_uneven_samples():
    t = np.array([0.0, 0.5, 2.0])
    assert time_weights(t).sum() == 2.0
    # a linear ramp 0..2 sampled unevenly: ∫x² dt by trapezoids, exactly as written out
    x = t[:, None]
    expected = np.sqrt((0.5 * (0 + 0.25) / 2 + 1.5 * (0.25 + 4) / 2) / 2.0)
    assert rms(x, t)[0] == pytest.approx(expected, rel=1e-15)
    with pytest.raises(LedlibError, match="strictly increasing"):
        time_weights([0.0, 0.0, 1.0])


def test_joint_rates_are_exact_for_a_quadratic():
    t = np.sort(np.random.default_rng(3).uniform(0, 2, 50))  # uneven times
    q = np.column_stack([1 + 2 * t - 3 * t**2, 0.5 * t**2])
    qd, qdd = joint_rates(t, q)
    np.testing.assert_allclose(qd, np.column_stack([2 - 6 * t, t]), atol=1e-9)
    np.testing.assert_allclose(qdd, np.column_stack([np.full_like(t, -6.0), np.ones_like(t)]), atol=1e-7)


def test_joint_rates_of_a_sine_within_the_central_difference_error():
    """Central differences of sin ωt: q̇ off by at most ω³h²/6 and q̈ by ω⁴h²/3 inside the record."""
    w, h = 3.0, 0.01
    t = np.arange(0.0, 4.0, h)
    qd, qdd = joint_rates(t, np.sin(w * t)[:, None])
    inside = slice(2, -2)
    assert np.abs(qd[inside, 0] - w * np.cos(w * t[inside])).max() <= w**3 * h**2 / 6
    assert np.abs(qdd[inside, 0] + w**2 * np.sin(w * t[inside])).max() <= w**4 * h**2 / 3


def test_joint_rates_refuse_bad_times():
    with pytest.raises(LedlibError, match="not strictly increasing at sample 2"):
        joint_rates([0.0, 0.1, 0.1, 0.2], np.zeros((4, 1)))


def test_a_case_csv_reads_back_with_its_own_rates(tmp_path):
    table = build_case("2")
    path = write_csv(table, tmp_path / "case2.csv")
    back = read_trajectory_csv(path, 4)
    expected = trajectory_from_case(table)
    np.testing.assert_allclose(back.q, expected.q, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(back.qdd, expected.qdd, rtol=1e-11, atol=1e-11)
    assert np.array_equal(back.holding, expected.holding)  # joint2_locked: the brake holds joint 2


def test_a_csv_of_q_alone_is_differentiated(tmp_path):
    """From q alone (100 Hz) the rates come within the central-difference error of the IK's."""
    table = build_case("1")
    path = tmp_path / "q.csv"
    rows = np.column_stack([table.t, table.q])
    np.savetxt(path, rows, delimiter=",", header="t_s,q1,q2,q3,q4", comments="", fmt="%.15g")
    back = read_trajectory_csv(path, 4)
    assert not back.holding.any()
    # the quintic time law has bounded jerk: |q̇ error| <= h² max|q'''| / 6 (about 5e-4 rad/s here)
    third = np.gradient(table.qdd, table.t, axis=0)
    h = 0.01
    bound = h**2 * np.abs(third).max(axis=0) / 6
    inside = slice(2, -2)
    assert np.all(np.abs(back.qd - table.qd)[inside].max(axis=0) <= 1.5 * bound)


@pytest.mark.parametrize(("text", "message"), [
    ("t_s,q1\n0,0\n0.1,x\n0.2,0\n", r"row 2 \(line 3\), column 'q1': 'x' is not a number"),
    ("t_s,q2\n0,0\n0.1,0\n0.2,0\n", "missing column q1"),
    ("t_s,q1\n0,0\n0.2,0\n0.1,0\n", r"row 3 \(line 4\), column 't_s': 0.1 s does not follow 0.2 s"),
    ("t_s,q1\n0,0\n0.1,0\n", "2 rows; a trajectory needs at least 3"),
    ("t_s,q1\n0,0\n0.1,inf\n0.2,0\n", "column 'q1': inf is not finite"),
])
def test_a_bad_trajectory_csv_names_file_row_and_column(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(LedlibError, match=message) as info:
        read_trajectory_csv(path, 1)
    assert str(path) in str(info.value)
