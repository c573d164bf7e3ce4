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

from .errors import LedlibError
from .model.link import Link
from .model.manipulator import Manipulator
from .paper.arm import paper_arm, paper_arm_numeric, paper_arm_parameters
from .validate import available_memory_bytes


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


#: The most joints :func:`benchmark` derives a closed form for (the Panda and the xArm7 have 7).
MAX_CLOSED_FORM_JOINTS = 7


def benchmark(samples=100_000, repeat=3, robot=None):
    """Time inverse dynamics of the paper's arm (or of ``robot``) by every available method.

    Parameters
    ----------
    samples : int
        Samples per timed call; refused up front (:func:`check_benchmark_size`) when not a
        positive integer or when its arrays would not fit in the available memory.
    repeat : int
        Best of this many calls.
    robot : Manipulator, optional
        Any numeric robot (a robot file, an imported URDF) instead of the paper's arm; its closed
        form row is then derived without simplification, for at most
        :data:`MAX_CLOSED_FORM_JOINTS` joints (beyond, sympy's derivation would take minutes).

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
    check_benchmark_size(samples, repeat, 4 if robot is None else robot.n)
    if robot is None:
        robot = paper_arm()
        closed = paper_arm_numeric()
        masses, lengths = paper_arm_parameters(robot)
        values = {f"{symbol}{i}": v for symbol, row in (("m", masses), ("l", lengths))
                  for i, v in enumerate(row, start=1)}
        values["g"] = -robot.gravity[2]
        closed_name = "ledlib closed form numeric() (sympy)"
    elif robot.n <= MAX_CLOSED_FORM_JOINTS:
        from .symbolic import closed_form

        closed, values = closed_form(robot, simplify=False).numeric(), {}
        closed_name = "ledlib closed form numeric() (sympy, unsimplified)"
    else:
        closed = None
    q, qd, qdd = _motion(robot.n, samples)
    runs = {
        "ledlib newton-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd, method="newton-euler"),
        "ledlib lagrange-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd, method="lagrange-euler"),
    }
    if closed is not None:
        runs[closed_name] = lambda: closed.inverse_dynamics(q, qd, qdd, **values)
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


#: Memory :func:`benchmark` holds per sample at its peak, bytes: q, qd, qdd and the reference
#: torques (4 float64 each, 128 B), one method's torques and the difference temporaries
#: (96 B) and pinocchio's per-sample result arrays (about 120 B). Measured at 10^6 samples:
#: 324 B (peak RSS) to 345 B (tracemalloc); rounded up.
BYTES_PER_SAMPLE = 400
#: What it holds whatever the count, bytes: the kernels' block temporaries (4096 samples a block)
#: and the compiled closed form.
FIXED_BYTES = 64 * 2**20
#: The limit where the available memory cannot be read (no ``/proc/meminfo``), bytes.
FALLBACK_LIMIT_BYTES = 4 * 2**30


def benchmark_memory_bytes(samples, joints=4):
    """Rough peak memory of ``benchmark(samples)``, bytes (:data:`BYTES_PER_SAMPLE` a sample of
    the paper's four joints, in proportion for ``joints``).

    >>> round(benchmark_memory_bytes(10**8) / 1e9, 1)  # GB
    40.1
    """
    return FIXED_BYTES + BYTES_PER_SAMPLE * int(samples) * max(int(joints), 4) // 4


def check_benchmark_size(samples, repeat=3, joints=4):
    """Refuse, before any work, counts that are not positive integers or arrays that would not fit.

    Parameters
    ----------
    samples : int
        Samples per timed call.
    repeat : int
        Best of this many calls (memory does not grow with it: one call's arrays live at a time).
    joints : int
        The robot's joint count.

    Raises
    ------
    LedlibError
        One line with the estimate (:func:`benchmark_memory_bytes`) and the memory available
        (:func:`available_memory_bytes`, else :data:`FALLBACK_LIMIT_BYTES`), both in GB.

    Examples
    --------
    >>> check_benchmark_size(1000)
    >>> check_benchmark_size(10**15)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ledlib.errors.LedlibError: bench: 1000000000000000 samples need about 400000000.1 GB of memory, more than ...
    """
    for name, value in (("samples", samples), ("repeat", repeat)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise LedlibError(f"bench: {name} must be a positive whole number, got {value!r}")
    need = benchmark_memory_bytes(samples, joints)
    available = available_memory_bytes()
    limit, where = ((available, "available (MemAvailable in /proc/meminfo)") if available is not None
                    else (FALLBACK_LIMIT_BYTES, "allowed where the available memory cannot be read"))
    if need > limit:
        raise LedlibError(f"bench: {samples} samples need about {need / 1e9:.1f} GB of memory, more than the "
                          f"{limit / 1e9:.1f} GB {where}; use fewer --samples")


#: The imported arm the URDF rows time: example-robot-data's UR5 (a test dependency), to its tool0.
UR5_URDF = ("ur_description/urdf/ur5_robot.urdf", "tool0")
#: The URDF rows time at most this many samples (their memory is not in :data:`BYTES_PER_SAMPLE`).
URDF_SAMPLES = 20_000


def urdf_benchmark(samples=URDF_SAMPLES, repeat=3):
    """Time an imported UR5: its import and closed form, and inverse dynamics beside pinocchio's.

    Parameters
    ----------
    samples : int
        Samples per timed call, at most :data:`URDF_SAMPLES`.
    repeat : int
        Best of this many calls.

    Returns
    -------
    steps : pandas.DataFrame or None
        ``step``, ``seconds``: importing the URDF (ledlib, and pinocchio's ``buildModelFromUrdf``),
        deriving its closed form without simplification and compiling its numeric code. None
        without ``example-robot-data``.
    dynamics : pandas.DataFrame or None
        As :func:`benchmark`, on the imported UR5, with ``us_per_joint`` (µs per sample per
        joint, to compare with the paper's four-joint arm); the reference is pinocchio's rnea on
        the model it builds from the same URDF.

    Examples
    --------
    >>> steps, dynamics = urdf_benchmark(samples=100, repeat=1)
    >>> bool((dynamics["max_rel_diff"] < 1e-9).all()), list(steps["step"])[0]
    (True, 'import the URDF (ledlib)')
    """
    import pinocchio as pin

    from .dynamics.pinocchio_bridge import pinocchio_inverse_dynamics
    from .model.urdf import example_robot_data, import_urdf
    from .symbolic import closed_form

    try:
        path = example_robot_data(UR5_URDF[0])
    except LedlibError:   # not installed: no rows
        return None, None
    check_benchmark_size(samples, repeat)
    samples = min(samples, URDF_SAMPLES)
    robot = import_urdf(path, tip=UR5_URDF[1]).robot
    model = pin.buildModelFromUrdf(str(path))
    q, qd, qdd = _motion(robot.n, samples)
    start = time.perf_counter()
    closed = closed_form(robot, simplify=False).numeric()
    closed.inverse_dynamics(q[:1], qd[:1], qdd[:1])   # its code is compiled at the first call
    derive = time.perf_counter() - start
    steps = pd.DataFrame([
        {"step": "import the URDF (ledlib)", "seconds": best_time(lambda: import_urdf(path, tip=UR5_URDF[1]), repeat)},
        {"step": "buildModelFromUrdf (pinocchio)", "seconds": best_time(lambda: pin.buildModelFromUrdf(str(path)),
                                                                        repeat)},
        {"step": "closed_form(simplify=False) and its numeric code", "seconds": derive}])
    runs = {"pinocchio rnea on its URDF model (loop over samples)":
            lambda: pinocchio_inverse_dynamics(model, q, qd, qdd),
            "ledlib newton-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd, method="newton-euler"),
            "ledlib lagrange-euler (batched)": lambda: robot.inverse_dynamics(q, qd, qdd),
            "ledlib closed form numeric() (unsimplified)": lambda: closed.inverse_dynamics(q, qd, qdd)}
    expected = next(iter(runs.values()))()
    rows = []
    for name, run in runs.items():
        seconds = best_time(run, repeat)
        rows.append({"method": name, "us_per_sample": seconds / samples * 1e6, "us_per_joint":
                     seconds / samples / robot.n * 1e6,
                     "max_rel_diff": float(np.abs(run() - expected).max() / np.abs(expected).max())})
    dynamics = pd.DataFrame(rows)
    dynamics["ratio_to_reference"] = dynamics["us_per_sample"] / dynamics["us_per_sample"].iloc[0]
    return steps, dynamics[["method", "us_per_sample", "us_per_joint", "ratio_to_reference", "max_rel_diff"]]


def print_workbook_benchmarks(samples, repeat):
    """Print the other layers' benchmark tables (``python -m ledlib bench`` on the paper's arm): an imported
    URDF beside pinocchio, the actuator sizing, the lightest-arm search beside NSGA-II, the control."""
    from .control.bench import control_benchmark
    from .design.bench import design_benchmark
    from .sizing.bench import sizing_benchmark

    steps, dynamics = urdf_benchmark(samples, repeat)
    if steps is not None:
        print(f"\nan imported URDF, example-robot-data's UR5 (6 joints): import and closed form, s; inverse "
              f"dynamics of {min(samples, URDF_SAMPLES)} samples beside pinocchio's rnea on its model of the URDF")
        print(steps.to_string(index=False, formatters={"seconds": "{:.3f}".format}))
        print(dynamics.to_string(index=False, formatters={
            "us_per_sample": "{:.3f}".format, "us_per_joint": "{:.3f}".format, "ratio_to_reference": "{:.3f}".format,
            "max_rel_diff": "{:.1e}".format}))

    print("\nactuator sizing: the whole selection on the defaults, and a 1000-variant design sweep")
    print(sizing_benchmark().to_string(index=False, formatters={"seconds": "{:.3f}".format,
                                                                "ms_per_variant": "{:.2f}".format}))
    print("\nthe lightest arm: the paper arm's full design space built and solved, beside NSGA-II at as many "
          f"evaluations\n{design_benchmark().to_string(index=False, float_format='{:.3f}'.format)}")
    print("\nclosed-loop simulation (RK4, 5 ms steps): one run, batched numpy and compiled, and a 50-scenario "
          "sweep of case I (10 speeds x 5 strategies) advanced as one batch; a run at x5 whose drives saturate, "
          "its steps whole and with the kinks in parts")
    print(control_benchmark().to_string(index=False, formatters={
        "simulated_s": "{:.2f}".format, "wall_s": "{:.2f}".format, "simulated_s_per_wall_s": "{:.1f}".format,
        "compile_s": "{:.2f}".format, "ratio_to_steps_whole": "{:.1f}".format}))
