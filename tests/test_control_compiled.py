"""The compiled closed loop (ledlib.control.compiled) against the batched one it stands in for.

The batched loop is the reference: it was checked against physics (energy, sag, tracking order)
in test_control.py. The compiled one must give its numbers, to rounding, for every law it knows.
"""

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.cases import build_case
from ledlib.control import (
    ALL_STRATEGIES,
    PD,
    ComputedTorque,
    Drive,
    Drives,
    ZeroTorque,
    case_reference,
    hold_reference,
    load_drives,
    make_controller,
    mismatched_model,
    simulate,
    stack_references,
)
from ledlib.control import compiled as compiled_loop
from ledlib.control.closed_loop import ClosedLoop

pytestmark = pytest.mark.skipif(not compiled_loop.available(), reason="numba is not installed")

ROBOT = paper_arm()
DRIVES = load_drives()
POSE = np.array([0.0, 0.3, -0.6, 0.2])   # rad


@pytest.fixture(scope="module")
def case1():
    return build_case("1", ROBOT)


def _agree(a, b, rtol=1e-12):
    """Both runs' states, torques and limit hits the same: relative to each series' size."""
    for name in ("q", "qd", "motor_torque_Nm", "joint_torque_Nm"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape
        assert np.abs(x - y).max() <= rtol * max(np.abs(x).max(), 1.0), name
    assert np.array_equal(a.saturated, b.saturated)
    assert np.array_equal(a.t_s, b.t_s) and a.labels == b.labels


@pytest.mark.parametrize("strategy", ALL_STRATEGIES)
@pytest.mark.parametrize("model", ["exact", "masses +10 %", "a 1 kg payload it assumes"])
def test_every_strategy_runs_as_the_batched_loop_runs_it(case1, strategy, model):
    believed = {"exact": ROBOT, "masses +10 %": mismatched_model(ROBOT, 10.0),
                "a 1 kg payload it assumes": mismatched_model(ROBOT, payload_kg=1.0)}[model]
    controller = make_controller(strategy, ROBOT, DRIVES, believed, poses=case1.q)
    ref = case_reference(case1, 1.5, part="case")
    loop = ClosedLoop(ROBOT, DRIVES, [controller], ref)
    found = compiled_loop.plan(loop)
    assert found is not None
    # a model with a payload is a closed form of its own, evaluated apart (by a controller that evaluates one)
    assert found.shared == (not controller.needs or model != "a 1 kg payload it assumes")
    _agree(simulate(ROBOT, DRIVES, [controller], ref), simulate(ROBOT, DRIVES, [controller], ref, compiled=True))


def test_the_torque_limits_and_the_initial_error_as_the_batched_loop(case1):
    ref = case_reference(case1, 4.0)   # four times as fast: joints 1 and 3 at the limit
    controller = make_controller("computed-torque", ROBOT, DRIVES)
    batched = simulate(ROBOT, DRIVES, [controller], ref, q0=ref.q[0, 0] + 0.02, qd0=[0.1, 0.0, -0.1, 0.0])
    assert batched.saturated.any()
    _agree(batched, simulate(ROBOT, DRIVES, [controller], ref, q0=ref.q[0, 0] + 0.02, qd0=[0.1, 0.0, -0.1, 0.0],
                             compiled=True))


def test_no_control_and_other_drives_as_the_batched_loop(case1):
    slow = DRIVES.replace(2, gear_ratio=80.0, coulomb_Nm=3.0)
    ref = case_reference(case1, 2.0, part="case")   # moving: friction at work
    for controller in (ZeroTorque(slow), make_controller("computed-torque", ROBOT, slow),
                       ComputedTorque(DRIVES, ROBOT, omega_rad_s=[20.0, 25.0, 30.0, 15.0], zeta=0.8,
                                      compensate_friction=False)):   # drives it believes other than the plant's
        _agree(simulate(ROBOT, slow, [controller], ref, check=False),   # unheld, the arm falls: no stability check
               simulate(ROBOT, slow, [controller], ref, check=False, compiled=True))


def test_a_divergence_is_reported_as_the_batched_loop_reports_it():
    strong = Drives(tuple(Drive(d.gear_ratio, d.inertia_kg_m2, d.efficiency, 0.0, 0.0, 1e12) for d in DRIVES.drives))
    huge = PD(strong, 1e9, 1e7)   # unchecked and far beyond RK4's stability
    messages = []
    for compiled in (False, True):
        with pytest.raises(LedlibError, match=r"scenario 0 \(.*\): the state became non-finite at t = ") as caught:
            simulate(ROBOT, strong, [huge], hold_reference(POSE, 1.0), q0=POSE + 0.01, check=False, compiled=compiled)
        messages.append(str(caught.value))
    assert messages[0] == messages[1]


def test_where_it_does_not_apply_the_batched_loop_runs(case1):
    pd = make_controller("pd", ROBOT, DRIVES)
    one = hold_reference(POSE, 0.1)

    class Custom(PD):   # a controller of the user's own: its law is not in the compiled loop
        pass

    custom = Custom(DRIVES, pd.kp_Nm_per_rad, pd.kd_Nms_per_rad)
    assert compiled_loop.plan(ClosedLoop(ROBOT, DRIVES, [pd, pd], stack_references([one, one]))) is None  # S = 2
    assert compiled_loop.plan(ClosedLoop(ROBOT, DRIVES, [custom], one)) is None
    assert compiled_loop.plan(ClosedLoop(ROBOT, DRIVES, [pd], one, fast=False)) is None
    _agree(simulate(ROBOT, DRIVES, [custom], one), simulate(ROBOT, DRIVES, [custom], one, compiled=True))
