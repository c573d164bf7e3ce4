"""Benchmark inverse dynamics: µs per sample, side by side with a reference run.

Times the batched Lagrange–Euler and Newton–Euler of ledlib and the compiled sympy closed
form on the paper's arm and, in the same process, pinocchio's ``rnea`` called sample by
sample (where pinocchio is installed), and reports every figure as a ratio to that
reference. Wall-clock numbers vary with the machine and its load; the ratios are what to
compare between runs.
"""

import time

import numpy as np
import pandas as pd

from .model.link import Link
from .model.manipulator import Manipulator
from .paper.arm import paper_arm, paper_arm_numeric, paper_arm_parameters


def best_time(function, repeat=3):
    """Best wall-clock time of ``repeat`` calls of ``function()``, seconds.

    >>> best_time(lambda: sum(range(10)), repeat=2) >= 0
    True
    """
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def random_chain(n, seed=0):
    """A random n-joint revolute chain with physically consistent links (a timing subject).

    >>> random_chain(6).n
    6
    """
    rng = np.random.default_rng(seed)
    links = []
    for _ in range(n):
        A = rng.normal(size=(3, 3))
        second_moment = 0.01 * A @ A.T
        links.append(Link(a=rng.uniform(0.1, 0.5), alpha=rng.uniform(-np.pi, np.pi), d=rng.uniform(-0.2, 0.2),
                          mass=rng.uniform(0.5, 5.0), com=rng.uniform(-0.2, 0.2, 3),
                          inertia=np.trace(second_moment) * np.eye(3) - second_moment))
    return Manipulator(links)


def _motion(n, samples, seed=1):
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (samples, n)), rng.normal(size=(samples, n)), rng.normal(size=(samples, n))


def cost_by_joints(joint_counts=(1, 2, 4, 6, 8), samples=2000, repeat=3):
    """µs per sample of batched L-E and N-E inverse dynamics against the number of joints.

    Parameters
    ----------
    joint_counts : sequence of int
        Chain sizes n to time (random revolute chains, :func:`random_chain`).
    samples : int
        Samples per timed call.
    repeat : int
        Best of this many calls.

    Returns
    -------
    pandas.DataFrame
        Columns ``joints``, ``lagrange_euler_us``, ``newton_euler_us``.

    Examples
    --------
    >>> table = cost_by_joints((1, 2), samples=100, repeat=1)
    >>> list(table.columns)
    ['joints', 'lagrange_euler_us', 'newton_euler_us']
    """
    rows = []
    for n in joint_counts:
        robot = random_chain(n)
        q, qd, qdd = _motion(n, samples)
        row = {"joints": n}
        for method in ("lagrange-euler", "newton-euler"):
            def call(robot=robot, q=q, qd=qd, qdd=qdd, method=method):
                return robot.inverse_dynamics(q, qd, qdd, method=method)
            row[method.replace("-", "_") + "_us"] = best_time(call, repeat) / samples * 1e6
        rows.append(row)
    return pd.DataFrame(rows)


def _pinocchio_loop(robot, q, qd, qdd):
    """A function running pinocchio's rnea sample by sample, or None without pinocchio."""
    try:
        from .dynamics.pinocchio_bridge import pinocchio_inverse_dynamics, to_pinocchio
        model = to_pinocchio(robot)
    except ImportError:
        return None
    return lambda: pinocchio_inverse_dynamics(model, q, qd, qdd)


def benchmark(samples=100_000, repeat=3):
    """Time inverse dynamics of the paper's arm by every available method.

    Returns
    -------
    pandas.DataFrame
        One row per method: ``method``, ``us_per_sample``, ``ratio_to_reference`` (to
        pinocchio's rnea loop when installed, else to ledlib's Newton–Euler) and
        ``max_rel_diff`` (largest |T − T_ref| / max |T_ref| over the samples).

    Examples
    --------
    >>> table = benchmark(samples=200, repeat=1)
    >>> bool((table["max_rel_diff"] < 1e-9).all())
    True
    """
    robot = paper_arm()
    q, qd, qdd = _motion(robot.n, samples)
    closed = paper_arm_numeric()
    masses, lengths = paper_arm_parameters(robot)
    values = {f"{symbol}{i}": v for symbol, row in (("m", masses), ("l", lengths)) for i, v in enumerate(row, start=1)}
    runs = {
        "ledlib newton-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd, method="newton-euler"),
        "ledlib lagrange-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd, method="lagrange-euler"),
        "ledlib closed form numeric() (sympy)": lambda: closed.inverse_dynamics(
            q, qd, qdd, g=-robot.gravity[2], **values),
    }
    reference = _pinocchio_loop(robot, q, qd, qdd)
    if reference is not None:
        runs = {"pinocchio rnea (loop over samples)": reference, **runs}
    reference_name = next(iter(runs))
    expected = runs[reference_name]()
    rows = []
    for name, run in runs.items():
        seconds = best_time(run, repeat)
        rows.append({"method": name, "us_per_sample": seconds / samples * 1e6,
                     "max_rel_diff": float(np.abs(run() - expected).max() / np.abs(expected).max())})
    table = pd.DataFrame(rows)
    table["ratio_to_reference"] = table["us_per_sample"] / table["us_per_sample"].iloc[0]
    return table[["method", "us_per_sample", "ratio_to_reference", "max_rel_diff"]]


def add_arguments(parser):
    """Options of ``python -m ledlib bench``."""
