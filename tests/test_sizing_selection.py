"""Selection: the motor-side formula by hand, checks that never fail on a selected pair, the lazy
search against brute force, infeasible and non-converging cases, and the design studies."""

import dataclasses

import numpy as np
import pytest

from ledlib.sizing import (
    Rules,
    Trajectory,
    case_trajectories,
    load_catalog,
    load_structure,
    material_study,
    pair_table,
    payload_study,
    relocation_study,
    size_arm,
)
from ledlib.sizing.checks import CHECK_KEYS, evaluate, feasible
from ledlib.sizing.selection import describe, joint_load, select_pairs


@pytest.fixture(scope="module")
def inputs():
    s = load_structure()
    return s, case_trajectories(s.robot), load_catalog()


@pytest.fixture(scope="module")
def result(inputs):
    return size_arm(*inputs)


def one_joint_cycle(T, qd, qdd, t):
    t = np.asarray(t, float)
    col = lambda x: np.broadcast_to(np.asarray(x, float), t.shape)[:, None].copy()  # noqa: E731
    return Trajectory("hand", t, np.cumsum(col(qd), axis=0) * 0.01, col(qd), col(qdd), np.zeros((len(t), 1), bool)), \
        col(T)[None]


def test_motor_torque_divides_by_eta_when_driving_and_multiplies_when_driven():
    """10 N·m through CSG-17-100 (N = 100, η = 0.7 assumed): 10/70 N·m while driving, 10·0.7/100 while driven."""
    pairs = pair_table(load_catalog())
    p = int(np.flatnonzero((pairs.gear == "CSG-17-100-2UH") & (pairs.motor == "kollmorgen-TBMS-6013-A"))[0])
    t = np.arange(0.0, 2.0, 0.01)
    cycle, T = one_joint_cycle(10.0, np.where(t < 1.0, 1.0, -1.0), 0.0, t)
    load = joint_load(0, [cycle], [T], [np.full_like(T, 0.01)])
    sel = describe(load, pairs, p, Rules(), 1, 0.0)
    driving, driven = 10 / (100 * 0.7), 10 * 0.7 / 100
    assert sel.motor_peak_torque_Nm == pytest.approx(driving, rel=1e-12)
    w = np.full(len(t), 0.01)
    w[[0, -1]] = 0.005
    expected = np.sqrt((w * np.where(t < 1.0, driving, driven) ** 2).sum() / w.sum())
    assert sel.motor_rms_torque_Nm == pytest.approx(expected, rel=1e-12)
    assert sel.motor_peak_speed_rpm == pytest.approx(100 * 60 / (2 * np.pi), rel=1e-12)


def test_motor_torque_accelerates_rotor_and_gear_input():
    """No load torque, q̈ = 10 rad/s²: T_m = (J_m + J_in) N q̈, from the catalog's kg·cm²."""
    pairs = pair_table(load_catalog())
    p = int(np.flatnonzero((pairs.gear == "CSG-17-100-2UH") & (pairs.motor == "kollmorgen-TBMS-6013-A"))[0])
    t = np.arange(0.0, 1.0, 0.01)
    cycle, T = one_joint_cycle(0.0, 0.5, 10.0, t)
    sel = describe(joint_load(0, [cycle], [T], [np.full_like(T, 0.01)]), pairs, p, Rules(), 1, 0.0)
    assert sel.motor_peak_torque_Nm == pytest.approx((0.141 + 0.079) * 1e-4 * 100 * 10, rel=1e-12)
    assert sel.reflected_inertia_kgm2 == pytest.approx(100**2 * (0.141 + 0.079) * 1e-4, rel=1e-12)


def test_the_selection_converges_and_every_check_of_every_pair_passes(result):
    assert result.converged and result.feasible and result.rounds == 3
    for sel in result.selections:
        assert [c.key for c in sel.checks] == list(CHECK_KEYS)
        for check in sel.checks:
            assert check.status == "pass" and check.margin >= 0, (sel.joint, check)
        assert sel.tightest_margin == min(c.margin for c in sel.checks)
    # the selected drives' masses are what the last round's arm carried
    carried = result.history[-1]["drive_kg"]
    assert [round(x, 12) for x in carried[1:]] == [round(s.drive_mass_kg, 12) for s in result.selections[1:]]


@pytest.mark.parametrize("change", [
    lambda s: s.with_material("steel"), lambda s: s.with_payload(3.0), lambda s: s.relocated((3, 4)),
])
def test_selected_pairs_never_fail_a_check_in_other_designs(inputs, change):
    s, cycles, catalog = inputs
    result = size_arm(change(s), cycles, catalog)
    assert result.feasible
    for sel in result.selections:
        assert all(c.status == "pass" and c.margin >= 0 for c in sel.checks), sel.joint


def test_the_lazy_search_finds_what_brute_force_finds(inputs):
    """Lightest feasible pair (ties: the larger tightest margin), for 6 designs and every joint."""
    s, cycles, catalog = inputs
    rules = Rules()
    pairs = pair_table(catalog, rules)
    from ledlib.sizing.model import load_columns

    columns = [load_columns(s, c) for c in cycles]
    theta = s.theta_batch(np.tile(s.assumed_drive_kg(), (6, 1)), np.linspace(1500, 8000, 6), np.linspace(0, 5, 6))
    torques, inertias = [c.torques(theta) for c in columns], [c.inertias(theta) for c in columns]
    for j in range(4):
        load = joint_load(j, cycles, torques, inertias)
        choice, _ = select_pairs(load, pairs, rules)
        everything = evaluate(load, pairs, np.broadcast_to(np.arange(len(pairs)), (6, len(pairs))), rules)
        ok, tightest, _ = feasible(everything, rules)
        ok &= ~np.isnan(pairs.mass_kg)
        for v in range(6):
            candidates = np.flatnonzero(ok[v])
            lightest = candidates[pairs.mass_kg[candidates] <= pairs.mass_kg[candidates].min() + 1e-12]
            assert choice[v] == lightest[np.argmax(tightest[v, lightest])], (j, v)


def test_no_feasible_pair_is_said_with_what_is_needed_and_the_best_there_is(inputs):
    s, cycles, catalog = inputs
    small = dataclasses.replace(catalog, gears=catalog.gears[catalog.gears["id"].str.startswith("CSG-14")])
    result = size_arm(s.with_payload(5.0), cycles, small)
    sel = result.selections[1]
    assert not sel.feasible and not result.feasible
    needed = 1.5 * result.requirements.peak_torque_Nm[1]
    assert sel.reason == (f"no catalog pair can do joint 2: needs {needed:.1f} N·m gear repeated peak torque T_R "
                          f"(safety factor included), the best has 36.0 N·m (CSG-14-100-2UH); would fix it: a larger "
                          f"gear size (one of {needed / 36:.3g} x this rating: another catalog, --catalog), or a load "
                          f"{36 / needed:.3g} x this one (payload, speed, acceleration)")


def test_a_loop_cut_short_says_it_did_not_converge(inputs):
    result = size_arm(*inputs, max_rounds=1)
    assert not result.converged and result.status.startswith("did not converge in 1 round:")


def test_unknown_figures_block_unless_accepted(inputs):
    s, cycles, catalog = inputs
    strict = size_arm(s, cycles, catalog)
    lenient = size_arm(s, cycles, catalog, Rules(accept_unknown=True))
    assert sum(sel.pair_mass_kg for sel in lenient.selections) <= sum(sel.pair_mass_kg for sel in strict.selections)
    flagged = [c for sel in lenient.selections for c in sel.checks if c.status == "unknown"]
    assert flagged and all(c.basis.startswith("unknown") or "unknown:" in c.basis for c in flagged)
    assert not any(c.status == "fail" for sel in lenient.selections for c in sel.checks)


def test_a_heavier_material_raises_the_proximal_torques(inputs):
    study = material_study(*inputs).table.set_index(["variant", "joint"])["peak_torque_Nm"]
    for joint in (1, 2, 3):
        assert study["steel", joint] > study["aluminium_6061", joint] > study["cfrp_quasi_isotropic", joint]


def test_drives_moved_to_the_base_lower_the_torques_at_joints_2_and_3(inputs):
    table = relocation_study(*inputs).table.set_index(["variant", "joint"])
    for joint in (2, 3):
        for figure in ("peak_torque_Nm", "rms_torque_Nm"):
            assert table.loc[("joints 3, 4 on link 1", joint), figure] < table.loc[("at the joints", joint), figure]


def test_payload_raises_every_torque_it_loads(inputs):
    table = payload_study(*inputs, [0.0, 1.0, 2.0, 4.0]).table
    peaks = table.pivot(index="payload_kg", columns="joint", values="peak_torque_Nm")
    assert (np.diff(peaks[[1, 2, 3, 4]].to_numpy(), axis=0) > 0).all()


def test_an_impossible_need_names_the_strongest_gear_and_a_short_number():
    from ledlib.sizing.infeasible import why_infeasible
    from ledlib.sizing.trajectory import Trajectory

    t = np.linspace(0.0, 1.0, 11)[:, None]
    cycle = Trajectory("hold", t[:, 0], 0 * t, 0 * t, 0 * t, np.zeros(t.shape, bool))
    pairs = pair_table(load_catalog())
    gears = load_catalog().gears
    peak = gears["repeated_peak_torque_Nm"].max()
    strongest_ids = set(gears["id"][gears["repeated_peak_torque_Nm"] == peak])
    strongest = next(name for name in dict.fromkeys(pairs.gear) if name in strongest_ids)   # the first in the pairs
    for torque in (1e6, 1e100):   # at 1e100 every margin is -1 to the last bit: the limit decides
        reason = why_infeasible(joint_load(0, [cycle], [torque + 0 * t[None]], [0 * t[None]]), pairs, Rules(), joint=2)
        found, fix = reason.split("; would fix it: ")
        assert found.endswith(f"the best has {peak:.1f} N·m ({strongest})"), reason
        assert f"needs {1.5 * torque:.3g} N·m" in found and len(found) < 160 and "a larger gear size" in fix
