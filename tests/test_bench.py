"""The benchmark runs, agrees with its reference, and its command line checks its options."""

import pytest

from ledlib import bench
from ledlib.__main__ import main


def test_benchmark_rows_agree_with_the_reference():
    table = bench.benchmark(samples=300, repeat=1)
    assert table["method"].iloc[0].startswith("pinocchio")
    assert {"ledlib newton-euler (batched)", "ledlib lagrange-euler (batched)",
            "ledlib closed form numeric() (sympy)"} <= set(table["method"])
    assert (table["max_rel_diff"] < 1e-12).all()
    assert table["ratio_to_reference"].iloc[0] == pytest.approx(1.0)
    assert (table["us_per_sample"] > 0).all()


def test_cost_by_joints_has_one_row_per_chain_size():
    table = bench.cost_by_joints((1, 3), samples=50, repeat=1)
    assert table["joints"].tolist() == [1, 3]
    assert (table[["lagrange_euler_us", "newton_euler_us"]] > 0).all().all()


def test_random_chain_is_reproducible_and_physical():
    a, b = bench.random_chain(5, seed=3), bench.random_chain(5, seed=3)
    assert [link.mass for link in a.links] == [link.mass for link in b.links]
    assert a.n == 5


def test_bench_command_prints_a_table(capsys):
    assert main(["bench", "--samples", "200", "--repeat", "1"]) == 0
    out = capsys.readouterr().out
    assert "ledlib newton-euler (batched)" in out and "ratio" in out
    assert "design: proven optimum, energy" in out and "design: NSGA-II, mass" in out


def test_bench_command_rejects_bad_counts(capsys):
    assert main(["bench", "--samples", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--samples" in err and len(err.strip().splitlines()) == 1


def test_a_long_chain_is_timed_without_its_closed_form():
    # sympy's unsimplified closed form grows steeply with the joints (20 joints: 20 s, 50: minutes),
    # so `bench --robot` on a long chain hung deriving it
    table = bench.benchmark(samples=10, repeat=1, robot=bench.random_chain(bench.MAX_CLOSED_FORM_JOINTS + 1, seed=1))
    assert not table["method"].str.contains("closed form").any()
    assert (table["max_rel_diff"] < 1e-9).all() and len(table) >= 2
