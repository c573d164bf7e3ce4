"""The search's executors: a two-worker LocalCluster gives the serial result; bad values are refused fast."""

import socket
import threading
import time
from functools import partial

import numpy as np
import pytest
from toy_design import every_design, mass_bound, toy

from ledlib import LedlibError
from ledlib.design.cluster import ClusterExecutor, design_executor, search_progress
from ledlib.design.front import pareto_front
from ledlib.design.search import branch_and_bound


def test_a_two_worker_local_cluster_and_its_scheduler_give_the_serial_results():
    problem, small = toy(11, parts=5, k=6), toy(13, parts=3, k=4)
    _, mass, _, feasible = every_design(problem)
    serial = branch_and_bound(problem.sizes, problem.mass_bound(), batch=64, chunk=16)
    assert serial.proven and serial.objective == mass[feasible].min()
    serial_front = pareto_front(small.sizes, small.two_bounds(), batch=256, chunk=16)
    with design_executor(workers=2) as (executor, dashboard):
        assert dashboard.startswith("http")
        assert len(executor.client.scheduler_info()["workers"]) == 2
        spread = branch_and_bound(problem.sizes, problem.mass_bound(), executor=executor, batch=64, chunk=16)
        front = pareto_front(small.sizes, small.two_bounds(), executor=executor, batch=256, chunk=16)
        # the same cluster reached as a running one, by its scheduler's address; a worker's is refused
        address, worker = executor.client.scheduler.address, next(iter(executor.client.scheduler_info()["workers"]))
        with design_executor(scheduler=address, timeout_s=5.0) as (remote, _):
            reached = branch_and_bound(problem.sizes, problem.mass_bound(), executor=remote, batch=64, chunk=16)
        with pytest.raises(LedlibError, match=r"is a Dask Worker, not a scheduler"), \
                design_executor(scheduler=worker, timeout_s=5.0):
            pass
    assert spread == serial and reached == serial
    assert len(serial_front.designs) >= 3 and front.designs == serial_front.designs
    assert np.array_equal(front.objective_2, serial_front.objective_2)
    assert (front.evaluated, front.boxes, front.pruned) == (serial_front.evaluated, serial_front.boxes,
                                                            serial_front.pruned)


@pytest.mark.parametrize("workers", [0, -1, 1e9, "x", 2.5, True, np.nan])
def test_bad_worker_counts_are_one_line_errors(workers):
    with pytest.raises(LedlibError, match=r"^workers: ") as info, design_executor(workers=workers):
        pass
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("scheduler", ["x", "http://host:8786", "tcp://", "tcp://a\n:1", 8786, "tcp://" + "a" * 300])
def test_bad_scheduler_addresses_are_one_line_errors(scheduler):
    with pytest.raises(LedlibError, match=r"^scheduler: .* is not a Dask scheduler address") as info, \
            design_executor(scheduler=scheduler):
        pass
    assert "\n" not in str(info.value)


def test_an_unreachable_scheduler_is_refused_within_its_timeout():
    start = time.perf_counter()
    with pytest.raises(LedlibError, match=r"^scheduler: cannot reach 'tcp://127\.0\.0\.1:9'") as info, \
            design_executor(scheduler="tcp://127.0.0.1:9", timeout_s=1.0):
        pass
    assert time.perf_counter() - start < 10 and "\n" not in str(info.value)


def test_a_server_that_never_answers_is_refused_not_waited_for():
    with socket.socket() as server:              # accepts connections (the kernel's backlog), says nothing
        server.bind(("127.0.0.1", 0))
        server.listen()
        address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
        start = time.perf_counter()
        with pytest.raises(LedlibError, match=r"cannot reach .*: no answer within 1 s"), \
                design_executor(scheduler=address, timeout_s=1.0):
            pass
    assert time.perf_counter() - start < 10


def test_workers_and_scheduler_together_are_refused():
    with pytest.raises(LedlibError, match="not both"), design_executor(workers=2, scheduler="tcp://127.0.0.1:9"):
        pass


def test_a_bound_that_cannot_be_pickled_is_named_before_any_task():
    unpicklable = partial(mass_bound, threading.Lock())
    with pytest.raises(LedlibError, match=r"cannot be sent to Dask workers \(cannot pickle '_thread\.lock'"):
        ClusterExecutor(client=None).map(unpicklable, [np.zeros((1, 1))], [np.zeros((1, 1))])


def test_progress_reaches_every_design_when_the_search_is_proven(capsys):
    problem = toy(3, parts=4, k=6)
    calls = []
    result = branch_and_bound(problem.sizes, problem.mass_bound(), batch=8,
                              progress=lambda settled, boxes: calls.append((settled, boxes)))
    settled, boxes = np.array(calls).T
    assert result.proven and len(calls) > 2
    assert np.all(np.diff(settled) >= 0) and np.all(np.diff(boxes) >= 0)
    assert (settled[-1], boxes[-1]) == (result.total, result.boxes)
    with search_progress(result.total, show=True) as bar:
        branch_and_bound(problem.sizes, problem.mass_bound(), batch=8, progress=bar)
    shown = capsys.readouterr().err
    assert "designs settled" in shown and "100%" in shown and f"{result.total / 1000:.2f}k" in shown


def test_the_front_reports_the_designs_it_settled():
    problem = toy(2, parts=3, k=4)
    calls = []
    front = pareto_front(problem.sizes, problem.two_bounds(), batch=4,
                         progress=lambda settled, boxes: calls.append((settled, boxes)))
    settled, boxes = np.array(calls).T
    assert front.proven and len(calls) > 2 and np.all(np.diff(settled) >= 0)
    assert (settled[-1], boxes[-1]) == (front.total, front.boxes)


def test_no_bar_under_pytest():
    with search_progress(10) as bar:
        assert bar is None
