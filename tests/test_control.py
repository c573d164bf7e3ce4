"""The control simulation: physics checks (energy, tracking, sag), limits, batching, bad input."""

import io
import warnings

import numpy as np
import pytest

from ledlib import LedlibError, paper_arm
from ledlib.cases import build_case
from ledlib.control import (
    PD,
    ComputedTorque,
    Drive,
    Drives,
    PDGravity,
    ZeroTorque,
    case_reference,
    fast_model,
    hold_reference,
    load_drives,
    make_controller,
    mismatched_model,
    pd_gains,
    simulate,
    stack_references,
)
from ledlib.control.energy import kinetic_energy, potential_energy
from ledlib.control.results import csv_columns, tracking_stats, write_run_csv

ROBOT = paper_arm()
DRIVES = load_drives()
POSE = np.array([0.0, 0.3, -0.6, 0.2])          # rad
RATES = np.array([1.0, 0.5, -0.5, 1.0])         # rad/s
STEP = 0.005                                    # s, the default step


@pytest.fixture(scope="module")
def case1():
    return build_case("1")


def _free_run(robot, drives, seconds=5.0, dt=STEP):
    ref = hold_reference(POSE, seconds, dt)
    run = simulate(robot, drives, [ZeroTorque(drives)], ref, q0=POSE, qd0=RATES, check=False)
    q, qd = run.q[:, 0], run.qd[:, 0]
    potential = potential_energy(robot, q)
    return kinetic_energy(robot, q, qd, drives) + potential, potential


def test_energy_is_conserved_without_gravity_friction_or_torque():
    # 5 s at 5 ms: measured drift 5e-12 (with drives), 2e-10 (bare arm, rotors of zero inertia)
    weightless = paper_arm(gravity=0.0)
    bare = Drives(tuple(Drive(1, 0.0, 1.0, 0.0, 0.0, 1.0) for _ in range(4)))
    for drives in (DRIVES.without_friction(), bare):
        energy, _ = _free_run(weightless, drives)
        assert np.ptp(energy) / energy[0] < 1e-6
        assert energy[0] > 1.0   # it did move: J


def test_kinetic_plus_potential_energy_is_conserved_under_gravity():
    # the potential comes from fkine and the links' com, independent of C(q): a wrong C breaks it
    energy, potential = _free_run(ROBOT, DRIVES.without_friction())
    assert np.ptp(energy) / abs(energy[0]) < 1e-6       # measured 1.4e-8
    assert np.ptp(potential) > 20.0                      # J: the arm really swung, trading V for kinetic energy


def test_energy_check_can_fail():
    # friction on: the energy must fall, so the conservation test above is not trivially true
    energy, _ = _free_run(ROBOT, DRIVES, seconds=1.0)
    assert energy[-1] < energy[0] - 1.0


def test_free_arm_falls_under_gravity():
    ref = hold_reference(POSE, 0.5, STEP)
    run = simulate(ROBOT, DRIVES.without_friction(), [ZeroTorque(DRIVES)], ref, check=False)
    assert run.q[-1, 0, 1] < POSE[1] - 0.05      # joint 2 drops


def test_computed_torque_with_the_exact_model_tracks_to_integration_error(case1):
    errors = []
    for dt in (0.01, 0.005):
        ref = case_reference(case1, speed=2.0, dt_s=dt, part="case", horizon_s=1.9)
        run = simulate(ROBOT, DRIVES, [make_controller("computed-torque", ROBOT, DRIVES)], ref)
        errors.append(np.abs(run.error_rad).max())
    assert errors[1] < 1e-7                       # rad; PD-type strategies are off by mrad here
    assert errors[0] / errors[1] > 8              # fourth order: halving the step cuts it ~16 times


def test_other_strategies_do_not_track_exactly(case1):
    ref = stack_references([case_reference(case1, 2.0, part="case")] * 2)
    names = ("pd-gravity", "computed-torque-diagonal")
    controllers = [make_controller(name, ROBOT, DRIVES, poses=case1.q) for name in names]
    run = simulate(ROBOT, DRIVES, controllers, ref)
    assert np.all(np.abs(run.error_rad).max(axis=(0, 2)) > 1e-4)


def _equilibrium(kp, q_ref):
    """Solve K_p (q_ref − q) = C(q) by Newton's method on the joint-side gains."""
    q = q_ref.copy()
    for _ in range(50):
        residual = kp * (q_ref - q) - ROBOT.gravity_terms(q)
        eps = 1e-7
        jacobian = np.stack([(kp * (q_ref - q - eps * e) - ROBOT.gravity_terms(q + eps * e) - residual) / eps
                             for e in np.eye(4)], axis=1)
        q = q - np.linalg.solve(jacobian, residual)
    return q


def test_pd_sags_as_its_gains_predict_and_gravity_compensation_removes_it():
    kp, kd = pd_gains(ROBOT, DRIVES, [POSE], omega_rad_s=20.0)
    ref = hold_reference(POSE, 4.0, STEP)
    run = simulate(ROBOT, DRIVES, [PD(DRIVES, kp, kd), PDGravity(DRIVES, kp, kd, model=ROBOT)],
                   stack_references([ref, ref]))
    sag = POSE - _equilibrium(kp, POSE)
    assert abs(sag[1]) > 0.01                                   # rad: joint 2 visibly sags ...
    assert np.allclose(run.error_rad[-1, 0], sag, rtol=0, atol=1e-8)  # ... by K_p e = C(q)
    assert np.abs(run.error_rad[-1, 1]).max() < 1e-9            # compensated: none
    assert abs(sag[0]) < 1e-12                                  # joint 1 carries no gravity


def test_torque_limits_hold(case1):
    ref = case_reference(case1, 4.0)      # the whole route four times as fast: joints 1 and 3 hit the limit
    run = simulate(ROBOT, DRIVES, [make_controller("computed-torque", ROBOT, DRIVES)], ref)
    assert np.all(np.abs(run.motor_torque_Nm) <= DRIVES.torque_limit_Nm * (1 + 1e-12))
    assert run.saturated.any()                                   # the limit was reached ...
    stats = tracking_stats(run)[0]
    assert stats.saturated_fraction.max() > 0
    assert np.allclose(run.joint_torque_Nm, run.motor_torque_Nm * DRIVES.torque_gain)
    assert np.allclose(stats.peak_motor_torque_Nm[stats.saturated_fraction > 0],
                       DRIVES.torque_limit_Nm[stats.saturated_fraction > 0])   # ... and held there


def test_a_batched_sweep_equals_the_runs_one_by_one(case1):
    names, speeds = ("pd", "computed-torque-diagonal", "computed-torque"), (1.0, 1.5)
    model = mismatched_model(ROBOT, 10.0)
    controllers = [make_controller(n, ROBOT, DRIVES, model, poses=case1.q) for n in names]
    batch = [(c, s) for c in controllers for s in speeds]
    ref = case_reference(case1, [s for _, s in batch], part="case")
    together = simulate(ROBOT, DRIVES, [c for c, _ in batch], ref)
    for k, (controller, speed) in enumerate(batch):
        alone = simulate(ROBOT, DRIVES, [controller], case_reference(case1, speed, part="case",
                                                                     horizon_s=ref.steps * ref.dt_s))
        assert np.allclose(together.q[:, k], alone.q[:, 0], rtol=0, atol=1e-12)
        assert np.allclose(together.motor_torque_Nm[:, k], alone.motor_torque_Nm[:, 0], rtol=0, atol=1e-10)


def test_halving_the_default_step_changes_the_errors_by_less_than_1e4_of_their_size(case1):
    runs = []
    for dt in (STEP, STEP / 2):
        ref = case_reference(case1, 1.0, dt, part="case", horizon_s=3.8)
        runs.append(simulate(ROBOT, DRIVES, [make_controller("pd-gravity", ROBOT, DRIVES, poses=case1.q)], ref))
    coarse, fine = runs[0].error_rad, runs[1].error_rad[::2]
    assert np.abs(coarse - fine).max() < 1e-4 * np.abs(fine).max()


def test_fast_model_and_manipulator_give_the_same_simulation(case1):
    q = case1.q[::50]
    fast = fast_model(ROBOT)
    assert np.allclose(fast.inertia_matrix(q), ROBOT.inertia_matrix(q), rtol=0, atol=1e-12)
    assert np.allclose(fast.velocity_terms(q, case1.qd[::50]), ROBOT.velocity_terms(q, case1.qd[::50]), atol=1e-12)
    ref = case_reference(case1, 1.0, part="case", horizon_s=0.5)
    ctrl = [make_controller("computed-torque-diagonal", ROBOT, DRIVES)]
    a, b = simulate(ROBOT, DRIVES, ctrl, ref), simulate(ROBOT, DRIVES, ctrl, ref, fast=False)
    assert np.allclose(a.q, b.q, rtol=0, atol=1e-12)


def test_a_mismatched_model_taken_as_the_plants_terms_scaled_gives_the_runs_of_its_own_evaluation(case1):
    # rows 0 and 2 share the -20 % model (a subset of the batch), row 1 is the plant's own model
    ref = stack_references([case_reference(case1, 1.0, part="case", horizon_s=0.5)] * 3)
    wrong, good = ComputedTorque(DRIVES, mismatched_model(ROBOT, -20.0)), ComputedTorque(DRIVES, ROBOT)
    run = simulate(ROBOT, DRIVES, [wrong, good, wrong], ref)
    slow = simulate(ROBOT, DRIVES, [wrong, good, wrong], ref, fast=False)  # every model evaluated on its own
    assert np.allclose(run.q, slow.q, rtol=0, atol=1e-12) and np.abs(run.error_rad[:, 0]).max() > 1e-4
    assert np.array_equal(run.q[:, 0], run.q[:, 2])


def test_reference_is_the_case_and_its_rates_are_its_derivatives(case1):
    ref = case_reference(case1, 1.5, dt_s=0.002)
    q, qd, qdd = ref.q[:, 0], ref.qd[:, 0], ref.qdd[:, 0]
    h = 0.001                                           # s, the half step
    assert np.allclose((q[2:] - q[:-2]) / (2 * h), qd[1:-1], atol=2e-4)
    # q̈ is continuous but the jerk jumps at the via points: leave out the samples beside them
    via = case1.starts / 1.5
    smooth = np.abs(ref.t_s[1:-1, None] - via[None]).min(axis=1) > 1.5 * h
    # central differences err by about (h²/6)·|d⁴q/dt⁴|: ~3e-3 rad/s² here, against |q̈| up to 27 rad/s²
    assert np.allclose(((qd[2:] - qd[:-2]) / (2 * h))[smooth], qdd[1:-1][smooth], atol=5e-3)
    assert np.allclose(ref.q[-1, 0], case1.q[-1]) and not ref.qd[-1].any()   # ends at rest at 9


def test_a_model_mismatch_costs_tracking(case1):
    ref = stack_references([case_reference(case1, 1.0, part="case")] * 2)
    good = ComputedTorque(DRIVES, ROBOT)
    wrong = ComputedTorque(DRIVES, mismatched_model(ROBOT, -20.0))
    run = simulate(ROBOT, DRIVES, [good, wrong], ref)
    peaks = np.abs(run.error_rad).max(axis=(0, 2))
    assert peaks[0] < 1e-6 < 1e-4 < peaks[1]
    assert [round(link.mass, 3) for link in mismatched_model(ROBOT, -20.0).links] == [6.4, 4.0, 2.4, 1.2]


def test_csv_has_the_columns_and_the_numbers(tmp_path, case1):
    run = simulate(ROBOT, DRIVES, [make_controller("pd", ROBOT, DRIVES)], case_reference(case1, 2.0, part="case"))
    path = write_run_csv(run, tmp_path / "run.csv")
    data = np.genfromtxt(path, delimiter=",", names=True)
    assert list(data.dtype.names) == csv_columns(4) == ["t_s", "q1", "q2", "q3", "q4", "q_ref1", "q_ref2", "q_ref3",
                                                        "q_ref4", "T1", "T2", "T3", "T4"]
    assert np.allclose(data["T2"], run.joint_torque_Nm[:, 0, 1]) and np.allclose(data["q_ref3"], run.q_ref[:, 0, 2])
    assert [p.name for p in tmp_path.iterdir()] == ["run.csv"]
    with pytest.raises(LedlibError, match="scenario 3 is out of range"):
        write_run_csv(run, io.StringIO(), scenario=3)


@pytest.mark.parametrize("make, message", [
    (lambda: PD(DRIVES, 0.0, 10.0), "kp_Nm_per_rad of joint 1 is 0: gains must be > 0"),
    (lambda: PD(DRIVES, 100.0, [10, 10, -1, 10]), "kd_Nms_per_rad of joint 3 is -1"),
    (lambda: PD(DRIVES, [1, 2], 10.0), "give one number or one per joint"),
    (lambda: PD(DRIVES, float("nan"), 10.0), "NaN or infinite"),
    (lambda: ComputedTorque(DRIVES, ROBOT, omega_rad_s=0.0), "omega_rad_s of joint 1 is 0"),
    (lambda: ComputedTorque(DRIVES, ROBOT, zeta=-0.5), "zeta of joint 1 is -0.5"),
    (lambda: ComputedTorque(DRIVES, ROBOT, inertia="none"), "inertia 'none' is not"),
    (lambda: PDGravity(DRIVES, 100.0, 10.0), "needs a model"),
    (lambda: make_controller("pid", ROBOT, DRIVES), "unknown strategy 'pid'"),
    (lambda: Drive(100, 1e-5, 0.7, 0, 0, 0.0), "torque_limit_Nm: 0 must be > 0"),
])
def test_bad_controllers_and_drives_are_refused(make, message):
    with pytest.raises(LedlibError, match=message.replace("(", r"\(").replace(")", r"\)")):
        make()


def test_unstable_gains_are_refused():
    upright = np.array([0.0, np.pi / 2, 0.0, 0.0])      # the arm pointing up: gravity pushes it away
    weak = PD(DRIVES, kp_Nm_per_rad=[10.0, 5.0, 5.0, 5.0], kd_Nms_per_rad=5.0)
    with pytest.raises(LedlibError, match=r"scenario 0 \(weak\): the gains are unstable"):
        simulate(ROBOT, DRIVES, [weak], hold_reference(upright, 1.0), labels=["weak"])
    stiff = PD(DRIVES, kp_Nm_per_rad=[10.0, 500.0, 500.0, 50.0], kd_Nms_per_rad=5.0)
    simulate(ROBOT, DRIVES, [stiff], hold_reference(upright, 0.1))      # enough gain: accepted


def test_a_step_too_large_is_refused_and_says_what_step_would_do():
    kp, kd = pd_gains(ROBOT, DRIVES, [POSE], omega_rad_s=20.0)
    with pytest.raises(LedlibError, match=r"step dt_s = 0.02 s is too large .* use dt_s <= 0.00[0-9]+ s"):
        simulate(ROBOT, DRIVES, [PD(DRIVES, kp, kd)], hold_reference(POSE, 1.0, 0.02))
    simulate(ROBOT, DRIVES, [PD(DRIVES, kp, kd)], hold_reference(POSE, 0.1, 0.005))   # the default step is fine


def test_non_finite_states_are_refused():
    pd = PD(DRIVES, *pd_gains(ROBOT, DRIVES, [POSE]))
    with pytest.raises(LedlibError, match="q0 contains NaN or infinite values: sample 0, joint 2"):
        simulate(ROBOT, DRIVES, [pd], hold_reference(POSE, 0.1), q0=[0.0, np.nan, 0.0, 0.0])
    strong = Drives(tuple(Drive(d.gear_ratio, d.inertia_kg_m2, d.efficiency, 0.0, 0.0, 1e12) for d in DRIVES.drives))
    huge = PD(strong, 1e9, 1e7)      # unchecked and far beyond RK4's stability: it must not go on silently
    with pytest.raises(LedlibError, match=r"scenario 0 \(.*\): the state became non-finite at t = "):
        simulate(ROBOT, strong, [huge], hold_reference(POSE, 1.0), q0=POSE + 0.01, check=False)


def test_sizes_must_match(case1):
    pd = PD(DRIVES, *pd_gains(ROBOT, DRIVES, [POSE]))
    with pytest.raises(LedlibError, match="2 controllers for 1 scenarios"):
        simulate(ROBOT, DRIVES, [pd, pd], hold_reference(POSE, 0.1))
    with pytest.raises(LedlibError, match="3 drives for a robot of 4 joints"):
        simulate(ROBOT, Drives(DRIVES.drives[:3]), [pd], hold_reference(POSE, 0.1))
    with pytest.raises(LedlibError, match="speed factors must be numbers > 0"):
        case_reference(case1, [1.0, 0.0])


def test_a_mass_mismatched_model_reuses_the_compiled_form_scaled():
    """D, h, C are linear in the J_i: a model with every J_i scaled is the compiled form times the factor."""
    from ledlib.control.model import fast_model, mismatched_model

    robot = paper_arm(lengths=(0.4, 0.42, 0.35, 0.15))  # a model no other test compiled
    fast_model(robot)
    for pct in (-20.0, 35.0):
        model = mismatched_model(robot, mass_error_pct=pct)
        fast = fast_model(model)
        assert fast._scale == pytest.approx(1 + pct / 100, rel=1e-12)
        q = np.random.default_rng(3).uniform(-2, 2, (20, 4))
        qd = np.random.default_rng(4).uniform(-2, 2, (20, 4))
        np.testing.assert_allclose(fast.inertia_matrix(q), model.inertia_matrix(q), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(fast.velocity_terms(q, qd), model.velocity_terms(q, qd), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(fast.gravity_terms(q), model.gravity_terms(q), rtol=1e-12, atol=1e-11)
    with_payload = fast_model(mismatched_model(robot, mass_error_pct=10.0, payload_kg=1.0))
    assert with_payload._scale == 1.0  # not a uniform scaling: compiled anew
    q = np.zeros((1, 4))
    np.testing.assert_allclose(with_payload.gravity_terms(q),
                               mismatched_model(robot, 10.0, 1.0).gravity_terms(q), rtol=1e-12)


def test_model_terms_of_a_fast_model_come_from_one_checked_call():
    from ledlib.control.closed_loop import ModelTerms
    from ledlib.control.model import fast_model

    model = fast_model(paper_arm())
    q, qd = np.array([[0.1, -0.3, 0.7, 0.2]]), np.array([[0.5, 1.0, -2.0, 0.3]])
    calls = []
    fused = model.coefficients
    model.coefficients = lambda *a: (calls.append(1), fused(*a))[1]
    terms = ModelTerms(model, q, qd)
    D, h, C = terms.D, terms.h, terms.C
    assert calls == [1]
    np.testing.assert_array_equal(D, model.inertia_matrix(q))
    np.testing.assert_array_equal(h, model.velocity_terms(q, qd))
    np.testing.assert_array_equal(C, model.gravity_terms(q))
    with pytest.raises(LedlibError, match="qd contains NaN"):
        fused(q, qd * np.nan)


def test_gains_beyond_any_float_are_one_line_errors_not_overflows():
    robot, drives = paper_arm(), load_drives()
    ref = hold_reference([0.0, 0.5, -1.0, 0.5], 0.1, 0.01)
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # no overflow warning on the way to the message
        with pytest.raises(LedlibError, match=r"^pd_gains: omega_rad_s of joint 1 is 1e\+300: .* <= 1e\+100$"):
            pd_gains(robot, drives, np.zeros((1, 4)), omega_rad_s=1e300)
        with pytest.raises(LedlibError, match=r"^ComputedTorque: omega_rad_s of joint 1 is 1e\+200: .* <= 1e\+100$"):
            ComputedTorque(drives, robot, omega_rad_s=1e200)
        for kp, kd in ((1e100, 1e100), (1e100, 1.0)):   # allowed gains, far too stiff for the step: said so,
            with pytest.raises(LedlibError, match=r"^simulate: step dt_s = 0.01 s is too large"):  # not "unstable"
                simulate(robot, drives, [PD(drives, kp, kd)], ref)   # from the rounding of the linearisation
        with pytest.raises(LedlibError, match=r"^PD: kp_Nm_per_rad of joint 1 is 1\.7e\+308"):
            simulate(robot, drives, [PD(drives, 1.7e308, 1.7e308)], ref)   # was numpy's LinAlgError from eigvals
