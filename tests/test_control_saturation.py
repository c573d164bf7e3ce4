"""A run whose drives saturate, against a reference solution that shares none of the integrator's code.

The reference: the same plant and law (computed torque with the diagonal of D, the drives' limits
and friction), written out here from the model's D, h, C, integrated by an adaptive Dormand–Prince
5(4) method with rtol 1e-10, the case's reference motion interpolated by quintic Hermite pieces on
a 50 µs grid that holds the route points. At five times the speed the drives saturate at every
joint; a fixed 5 ms RK4 step taken whole errs by ~0.9 mrad at the limits' kinks, done in parts
(``simulate(..., refine=True)``, the default) it is as accurate as a run with the limits lifted.
"""

import numpy as np
import pytest

from ledlib import paper_arm
from ledlib.cases import build_case
from ledlib.control import case_reference, fast_model, load_drives, make_controller, simulate
from ledlib.control import compiled as compiled_loop
from ledlib.control.reference import evaluate_case

ROBOT = paper_arm()
SPEED = 5.0
STEP = 0.005             # s
ACCURACY_RAD = 3e-5      # stated in notebook 07: measured 1.6e-5 saturating, 1.4e-5 with the limits lifted
ACCURACY_NM = 0.1        # the joint torques, N·m: measured 0.016 saturating, 0.047 with the limits lifted


class _Motion:
    """The case's reference at speed s at any time: quintic Hermite pieces between exact samples.

    Each piece's coefficients (in u = (t − t_i) / h) are worked out once, so a call is one lookup and
    three small dot products (the integrator asks ~60,000 times).
    """

    def __init__(self, table, speed, horizon_s):
        end = float(table.t[-1])
        knots = np.union1d(np.linspace(0.0, horizon_s, int(horizon_s / 5e-5) + 1),
                           np.asarray(table.starts, dtype=float) / speed)       # the route points are knots
        self.t = knots[knots <= horizon_s]
        q, qd, qdd = evaluate_case(table, np.minimum(self.t * speed, end))
        qd, qdd = qd * speed, qdd * speed**2
        self.h = np.diff(self.t)
        h = self.h[:, None]
        p0, v0, a0, p1, v1, a1 = q[:-1], h * qd[:-1], h**2 * qdd[:-1], q[1:], h * qd[1:], h**2 * qdd[1:]
        self.c = np.stack([p0, v0, a0 / 2, 10 * (p1 - p0) - 6 * v0 - 4 * v1 - 1.5 * a0 + 0.5 * a1,
                           -15 * (p1 - p0) + 8 * v0 + 7 * v1 + 1.5 * a0 - a1,
                           6 * (p1 - p0) - 3 * v0 - 3 * v1 - 0.5 * a0 + 0.5 * a1], axis=1)   # (pieces, 6, n)

    def __call__(self, t):
        i = int(np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2))
        c, h = self.c[i], self.h[i]
        u = (t - self.t[i]) / h
        powers = u ** _POWERS
        q = powers @ c
        qd = (_POWERS[1:] * powers[:-1]) @ c[1:] / h
        qdd = (_POWERS[2:] * _POWERS[1:-1] * powers[:-2]) @ c[2:] / h**2
        return q, qd, qdd


_POWERS = np.arange(6.0)


def _closed_loop(drives, controller, motion):
    """ẏ(t, y) of the arm under computed torque with the diagonal of D, from the model's D, h, C."""
    model = fast_model(ROBOT)
    kp, kd = controller.kp_per_s2, controller.kd_per_s
    reflected, gain, limit = drives.reflected_inertia_kg_m2, drives.torque_gain, drives.torque_limit_Nm

    def rate(t, y):
        q, qd = y[:4], y[4:]
        D, h, C = (x[0] for x in model.coefficients(q[None], qd[None]))
        q_r, qd_r, qdd_r = motion(t)
        v = qdd_r + kd * (qd_r - qd) + kp * (q_r - q)
        friction = drives.friction(qd)
        command = ((reflected + np.diag(D)) * v + h + C + friction) / gain
        tau = np.clip(command, -limit, limit)
        qdd = np.linalg.solve(D + np.diag(reflected), gain * tau - h - C - friction)
        return np.concatenate([qd, qdd]), gain * tau

    return rate


# Dormand–Prince 5(4): nodes, stage weights, 5th- and 4th-order weights
_C = (0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1)
_A = ((), (1 / 5,), (3 / 40, 9 / 40), (44 / 45, -56 / 15, 32 / 9),
      (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
      (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
      (35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84))
_B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
_B4 = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])


def _dormand_prince(rate, y0, times, rtol=1e-10, atol=1e-12):
    """y at each of ``times`` (the first is the start), adaptive steps that land on every output time.

    First same as last: the seventh stage of an accepted step is ẏ at its end (``_A[6]`` is ``_B5``),
    the first stage of the next step; a rejected step keeps its first stage.
    """
    t, y, h, out = times[0], np.array(y0, dtype=float), 1e-4, [np.array(y0, dtype=float)]
    first = rate(t, y)[0]
    for target in times[1:]:
        while t < target - 1e-15:
            h = min(h, target - t)
            k = [first]
            for i in range(1, 7):
                k.append(rate(t + _C[i] * h, y + h * sum(a * kk for a, kk in zip(_A[i], k, strict=False)))[0])
            y5 = y + h * sum(b * kk for b, kk in zip(_B5, k, strict=True))
            y4 = y + h * sum(b * kk for b, kk in zip(_B4, k, strict=True))
            error = np.max(np.abs(y5 - y4) / (atol + rtol * np.maximum(np.abs(y), np.abs(y5))))
            if error <= 1:
                t, y, first = t + h, y5, k[6]
            h *= min(5.0, max(0.2, 0.9 * error ** -0.2)) if error > 0 else 5.0
        t = target
        out.append(y.copy())
    return np.array(out)


@pytest.fixture(scope="module", params=["drives saturate", "limits lifted"])
def solved(request):
    drives = load_drives()
    if request.param == "limits lifted":
        for j in range(1, 5):
            drives = drives.replace(j, torque_limit_Nm=1e6)
    table = build_case("1", ROBOT)
    controller = make_controller("computed-torque-diagonal", ROBOT, drives)
    reference = case_reference(table, SPEED, STEP)          # the whole route, 1.49 s
    horizon = reference.steps * STEP
    rate = _closed_loop(drives, controller, _Motion(table, SPEED, horizon))
    t = reference.t_s[::2]
    y = _dormand_prince(rate, np.concatenate([reference.q[0, 0], reference.qd[0, 0]]), t)
    torque = np.array([rate(ti, yi)[1] for ti, yi in zip(t, y, strict=True)])
    return request.param, drives, controller, reference, y, torque


def _errors(run, y, torque):
    return np.abs(run.q[:, 0] - y[:, :4]).max(), np.abs(run.joint_torque_Nm[:, 0] - torque).max()


def test_a_run_is_as_accurate_when_the_drives_saturate_as_when_they_do_not(solved):
    kind, drives, controller, reference, y, torque = solved
    run = simulate(ROBOT, drives, [controller], reference)
    saturating = run.saturated[:, 0].mean(axis=0)
    if kind == "drives saturate":
        assert (saturating > 0.02).all()          # every drive at its limit for part of the run
    else:
        assert not run.saturated.any()
    q_error, torque_error = _errors(run, y, torque)
    assert q_error < ACCURACY_RAD and torque_error < ACCURACY_NM, (q_error, torque_error)


def test_taken_whole_the_steps_miss_the_kinks(solved):
    kind, drives, controller, reference, y, torque = solved
    q_error = _errors(simulate(ROBOT, drives, [controller], reference, refine=False), y, torque)[0]
    # the limits' kinks, and the route points, which fall inside steps at x5 (every 2 ms, steps of 5 ms)
    assert q_error > (5e-4 if kind == "drives saturate" else 1e-4), q_error


@pytest.mark.skipif(not compiled_loop.available(), reason="numba is not installed")
def test_the_compiled_loop_does_the_same_steps_in_parts(solved):
    _, drives, controller, reference, *_ = solved
    batched = simulate(ROBOT, drives, [controller], reference)
    compiled = simulate(ROBOT, drives, [controller], reference, compiled=True)
    assert np.abs(batched.q - compiled.q).max() < 1e-12
    assert np.abs(batched.joint_torque_Nm - compiled.joint_torque_Nm).max() < 1e-9
    assert np.array_equal(batched.saturated, compiled.saturated)
