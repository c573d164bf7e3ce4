"""Why no pair can do a joint: the best candidate of a class that could do the job (ledlib.sizing.infeasible)."""

import csv
import re
import subprocess
import sys

import numpy as np
import pytest

from ledlib.files import DATA_DIR
from ledlib.sizing import Rules, load_catalog, pair_table
from ledlib.sizing.checks import CHECK_KEYS, CHECKS, evaluate
from ledlib.sizing.infeasible import ORDER, why_infeasible
from ledlib.sizing.selection import _passes, joint_load, select_pairs, selectable
from ledlib.sizing.trajectory import Trajectory

ACTUATORS = DATA_DIR / "actuators"


def small_catalog(folder, gears, motors):
    """A catalog folder holding only the rows ``gears`` and ``motors`` of today's tables, copied as they are."""
    for name, ids in (("strain_wave_gears.csv", gears), ("servo_motors.csv", motors)):
        with open(ACTUATORS / name, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
        with open(folder / name, "w", newline="", encoding="utf-8") as f:
            csv.writer(f).writerows([rows[0], *(r for r in rows[1:] if r[0] in ids)])
    return load_catalog(folder)


def slow_turn(torque_Nm, speed_rad_s=0.1):
    """One joint turning at a constant speed against a constant torque, no inertia (a JointLoad)."""
    t = np.linspace(0.0, 1.0, 21)[:, None]
    cycle = Trajectory("turn", t[:, 0], speed_rad_s * t, speed_rad_s + 0 * t, 0 * t, np.zeros(t.shape, bool))
    return joint_load(0, [cycle], [torque_Nm + 0 * t[None]], [0 * t[None]])


def test_the_order_narrows_by_every_check_once():
    assert sorted(ORDER) == sorted(CHECK_KEYS)


def test_the_candidate_is_a_gear_that_carries_the_load_not_the_largest_motor_margin(tmp_path):
    # CSG-20-160 (T_R 120 N·m) cannot carry 150 N·m x 1.5 = 225 N·m; CSG-40-50 (T_R 523 N·m) can. At the motor
    # (η 0.7) ratio 160 needs 1.5 x 150 / (160 x 0.7) = 2.01 N·m and ratio 50 needs 6.43 N·m, so with the same motor
    # (TBMS-6051, 1.16 N·m continuous) the small gear has the larger motor margin: the naive pick, of the wrong class.
    catalog = small_catalog(tmp_path, {"CSG-20-160-2UH", "CSG-40-50-2UH"},
                            {"kollmorgen-TBMS-6013-A", "kollmorgen-TBMS-6051-A"})
    pairs = selectable(pair_table(catalog), Rules())
    load = slow_turn(150.0)
    assert select_pairs(load, pairs, Rules())[0][0] == -1
    rms = evaluate(load, pairs, np.arange(len(pairs))[None], Rules())["motor_rms_torque"]["margin"][0]
    naive = int(np.argmax(rms))
    assert (pairs.gear[naive], pairs.motor[naive]) == ("CSG-20-160-2UH", "kollmorgen-TBMS-6051-A")
    reason = why_infeasible(load, pairs, Rules(), joint=2)
    assert "CSG-20-160" not in reason, reason
    need, have = 1.5 * 150 / (50 * 0.7), 1.16
    assert (f"needs {need:.1f} N·m motor continuous (RMS) torque" in reason
            and f"the best has {have:.1f} N·m (kollmorgen-TBMS-6051-A with CSG-40-50-2UH)" in reason), reason
    assert "of the 2 pairs that pass the gear torque" in reason and f"a motor of {need / have:.3g} x" in reason


def test_a_speed_that_binds_names_the_ratio_that_would_fix_it(tmp_path):
    # 3 rad/s through ratio 160, with the speed safety factor 1.1: 5042 rpm at the gear's input, above CSG-25's
    # average input speed limit; the ratio that would fix it is 160 x limit / 5042 (here ~111)
    catalog = small_catalog(tmp_path, {"CSG-25-160-2UH"}, {"kollmorgen-TBMS-6013-A"})
    pairs = selectable(pair_table(catalog), Rules())
    reason = why_infeasible(slow_turn(20.0, speed_rad_s=3.0), pairs, Rules(), joint=1)
    with open(ACTUATORS / "strain_wave_gears.csv", newline="", encoding="utf-8") as f:
        limit_rpm = next(float(r["average_input_speed_limit_rpm"]) for r in csv.DictReader(f)
                         if r["id"] == "CSG-25-160-2UH")
    need_rpm = 1.1 * 3.0 * 160 * 30 / np.pi
    assert need_rpm > limit_rpm and "of the 1 pair that passes the gear torque" in reason
    assert f"needs {need_rpm:.1f} rpm gear average input speed" in reason, reason
    assert f"a ratio of at most {160 * limit_rpm / need_rpm:.0f} (now 160)" in reason, reason


def test_an_impossible_payload_names_a_useful_candidate_and_exits_3(tmp_path):
    payload = "20"  # kg: joint 2 needs about 182 N·m, beyond every motor the fully rated pairs offer
    out = tmp_path / "size.csv"
    done = subprocess.run([sys.executable, "-m", "ledlib", "size", "--payload", payload, "--csv", str(out)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 3, done.stderr
    with open(out, newline="", encoding="utf-8") as f:
        rows = {int(r["joint"]): r for r in csv.DictReader(f)}
    with open(ACTUATORS / "strain_wave_gears.csv", newline="", encoding="utf-8") as f:
        repeated_peak = {r["id"]: float(r["repeated_peak_torque_Nm"]) for r in csv.DictReader(f)}
    joint = rows[2]
    assert joint["gear"] == "" and joint["infeasible_reason"].startswith("no catalog pair can do joint 2"), joint
    named = [g for g in repeated_peak if f"with {g})" in joint["infeasible_reason"]]
    assert len(named) == 1, joint["infeasible_reason"]
    # the named gear carries the joint's peak with the safety factor (it is the motor that is short)
    assert repeated_peak[named[0]] >= 1.5 * float(joint["peak_torque_Nm"]), joint["infeasible_reason"]
    assert "would fix it: a motor of" in joint["infeasible_reason"]


@pytest.mark.parametrize("accept_unknown", [False, True])
def test_the_candidate_passes_every_check_before_the_one_that_binds(accept_unknown):
    # today's catalog: strain-wave gears up to 841 N·m and planetary gearheads of a few N·m at ratios up to 100
    rules, catalog = Rules(accept_unknown=accept_unknown), load_catalog()
    pairs = selectable(pair_table(catalog, rules), rules)
    words = {what: key for key, what, _ in CHECKS}
    order = list(ORDER)
    named = 0
    for torque, speed in ((120.0, 0.5), (180.0, 0.7), (400.0, 2.0), (2000.0, 0.5)):
        load = slow_turn(torque, speed)
        if select_pairs(load, pairs, rules)[0][0] >= 0:
            continue
        reason = why_infeasible(load, pairs, rules, joint=2)
        key = next(k for w, k in sorted(words.items(), key=lambda item: -len(item[0])) if w in reason)
        part = re.search(r"\((\S+) with (\S+)\)|\((\S+)\)[,;]", reason)
        motor, gear = (part[1], part[2]) if part[1] else (None, part[3])
        index = np.flatnonzero((pairs.gear == gear) & ((pairs.motor == motor) if motor else True))[:1]
        result = evaluate(load, pairs, index[None], rules)
        earlier = order[:order.index(key)]
        assert all(_passes(result, k, rules)[0, 0] for k in earlier), (reason, earlier)
        assert not _passes(result, key, rules)[0, 0], reason
        named += 1
    assert named >= 2
