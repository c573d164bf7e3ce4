"""The exact Pareto front of two objectives over a discrete design space, by bounded searches.

The problem is given as ``bounds(lo, hi) -> (low_1, low_2, infeasible)`` on boxes (int arrays
(B, V)): lower bounds of both objectives over each box (objective 1 the moving mass, objective 2
the tool's deflection or the cycle time) and whether every design in it fails a check; exact on
single designs, like the bound of :func:`~ledlib.design.search.branch_and_bound`.

The front is found by an **epsilon-constraint sweep**, each step two proven searches:

1. the least objective 1 among the feasible designs with objective 2 below the level ``L``
   (at first ``L = inf``): ``m``;
2. the least objective 2 among those with objective 2 below ``L`` and objective 1 at most ``m``:
   ``g`` — the tie-break that makes ``(m, g)`` non-dominated;

then ``L = g``, until nothing feasible is left below it. Why this is the whole front, exactly:
each ``(m, g)`` is the lexicographic least (objective 1, then 2) of the designs with objective 2
below ``L``, so no design dominates it; and a non-dominated ``(a, b)`` with ``g <= b < L`` has
``a >= m`` (``m`` is least there), so it is ``(m, g)`` itself (else ``(m, g)`` dominates it). Every
level ``L`` is a front point's objective 2, so the steps cover every ``b``. No sampling is involved;
designs with equal objective pairs appear once (one design per point). The sweep is exact only if
every search is proven: :class:`Front` says whether they all were.
"""

from dataclasses import dataclass
from functools import partial

import numpy as np

from .search import branch_and_bound


@dataclass(frozen=True)
class Front:
    """The non-dominated designs, by objective 1 rising (objective 2 falling).

    ``designs`` (P,) index tuples; ``objective_1``, ``objective_2`` (P,) their objectives;
    ``searches`` the bounded searches run, ``evaluated`` / ``boxes`` their counts summed;
    ``proven`` whether every search was proven (then the front is exact).
    """

    designs: tuple
    objective_1: np.ndarray
    objective_2: np.ndarray
    searches: int
    evaluated: int
    boxes: int
    proven: bool


def objective_1_below(bounds, level_2, lo, hi):
    """Objective 1's bound, a box infeasible when its objective 2 cannot be below ``level_2``."""
    low_1, low_2, infeasible = bounds(lo, hi)
    return low_1, np.asarray(infeasible, dtype=bool) | (np.asarray(low_2) >= level_2)


def objective_2_within(bounds, level_1, level_2, lo, hi):
    """Objective 2's bound, a box infeasible when objective 1 cannot be at most ``level_1`` or
    objective 2 below ``level_2``."""
    low_1, low_2, infeasible = bounds(lo, hi)
    low_2 = np.asarray(low_2, dtype=float)
    return low_2, np.asarray(infeasible, dtype=bool) | (np.asarray(low_1) > level_1) | (low_2 >= level_2)


def pareto_front(sizes, bounds, executor=None, progress=None, **options):
    """The exact front of objective 1 against objective 2 (both minimised) by the sweep above.

    Parameters
    ----------
    sizes : sequence of int
        Choices per variable.
    bounds : callable
        ``bounds(lo, hi) -> (low_1, low_2, infeasible)``; picklable (a ``functools.partial`` of a
        module-level function) when ``executor`` is a cluster's.
    executor, options
        Passed to every :func:`~ledlib.design.search.branch_and_bound` (``batch``, ``chunk``,
        ``max_boxes``).
    progress : callable, optional
        ``progress(points, boxes)`` after each point found and at the end: the front's points so
        far and the boxes bounded by all searches (``search_progress(None, unit="point")``'s bar).

    Returns
    -------
    Front

    Examples
    --------
    Two parts of three sizes each: mass ``i + j``, deflection ``2 (2 − i) + (2 − j)²``, feasible
    when ``i + j >= 1``:

    >>> import numpy as np
    >>> def bounds(lo, hi):
    ...     return lo.sum(axis=1), 2 * (2 - hi[:, 0]) + (2 - hi[:, 1]) ** 2, hi.sum(axis=1) < 1
    >>> front = pareto_front([3, 3], bounds)
    >>> front.designs, front.objective_1.tolist(), front.objective_2.tolist(), front.proven
    (((0, 1), (1, 1), (2, 1), (2, 2)), [1.0, 2.0, 3.0, 4.0], [5.0, 3.0, 1.0, 0.0], True)
    """
    designs, first, second = [], [], []
    searches = evaluated = boxes = 0
    proven, level_2 = True, np.inf
    while True:
        least_1 = branch_and_bound(sizes, partial(objective_1_below, bounds, level_2), executor=executor,
                                   **options)
        searches, evaluated, boxes = searches + 1, evaluated + least_1.evaluated, boxes + least_1.boxes
        proven = proven and least_1.proven
        if least_1.design is None:
            break
        least_2 = branch_and_bound(sizes, partial(objective_2_within, bounds, least_1.objective, level_2),
                                   executor=executor, **options)
        searches, evaluated, boxes = searches + 1, evaluated + least_2.evaluated, boxes + least_2.boxes
        proven = proven and least_2.proven
        design = least_2.design if least_2.design is not None else least_1.design
        point = np.array([design])
        low_1, low_2, _ = bounds(point, point)
        designs.append(design)
        first.append(float(low_1[0]))
        second.append(float(low_2[0]))
        level_2 = second[-1]
        if progress is not None:
            progress(len(designs), boxes)
    if progress is not None:
        progress(len(designs), boxes)
    return Front(tuple(designs), np.array(first), np.array(second), searches, evaluated, boxes, proven)
