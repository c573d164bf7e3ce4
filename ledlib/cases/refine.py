"""The minimum clearance between samples (:func:`refine_clearance`).

Along a straight Cartesian segment the arm's configuration depends only on the path fraction
s (:class:`~ledlib.cases.build.RouteGeometry`), so the clearance is a function c(s) on each
segment whatever the time law; the samples only say where to start looking.

**Why the bound holds.** The clearance of a link is the distance between two segments less
the radii; moving each end of the link by at most δ moves every point of it by at most δ, so
its clearance changes by at most δ: the clearance, and its minimum over the links, is
1-Lipschitz in the frame origins. Between two evaluated points a and b whose frame origins are
at most D apart, a point in between lies within λD of a and (1 − λ)D of b (for origins moving
along near-straight lines: the excess of an arc over its chord is of order D³/R², R the arc's
radius), so there ``c ≥ (c_a + c_b − D) / 2``, the interval's lower bound. Branch and bound in
s: every interval whose lower bound is below the best clearance found is halved until its
frame origins are less than :data:`REFINE_TOLERANCE_M` apart, and any interval whose origins
are more than :data:`REFINE_COARSE_M` apart is halved whatever its bound (so the straight-line
assumption is never leaned on at a coarse spacing). At the end the true minimum lies at most
``bound_m`` (≤ half the tolerance) below the reported one.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError
from ..workcell.trajectory import quintic_inverse

#: Frame origins of neighbouring evaluated points closer than this end the refinement, m.
REFINE_TOLERANCE_M = 0.5e-3
#: Intervals whose frame origins are farther apart than this are always halved, m.
REFINE_COARSE_M = 5e-3
#: Evaluated points within this of the minimum count as the minimum: the first in time wins, m.
CLEARANCE_TIE_M = 1e-12
_MAX_LEVELS = 64


@dataclass(frozen=True)
class RefinedMinimum:
    """Where a route's clearance is smallest, between samples included.

    Attributes
    ----------
    segment : int
        0-based segment.
    s : float
        Path fraction on it, 0..1.
    t_s : float
        When the tool is there, s (the quintic law inverted).
    link_clearance : numpy.ndarray, (L,)
        Clearance of every link there, m.
    sample : int or None
        The sample index if the minimum is a sample, else None.
    bound_m : float
        The true minimum is at most this below ``link_clearance.min()``, m.
    evaluations : int
        Points evaluated between samples.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> low = refine_clearance(build_case("direct", move_time_s=0.11))  # 11 periods: no sample over point 8
    >>> low.segment, round(low.s, 4), round(float(low.link_clearance.min()) * 1000, 1), low.sample is None
    (6, 0.5, -37.2, True)
    """

    segment: int
    s: float
    t_s: float
    link_clearance: np.ndarray
    sample: object
    bound_m: float
    evaluations: int


def _segment_text(geo, segment):
    return f"{geo.route[segment]}->{geo.route[segment + 1]}"


def refine_clearance(table, tolerance_m=REFINE_TOLERANCE_M, coarse_m=REFINE_COARSE_M):
    """The smallest clearance of a case's route, refined between its samples.

    Parameters
    ----------
    table : CaseTable
        With its ``geometry`` (as :func:`ledlib.cases.build_case` makes it). Its per-sample
        ``link_clearance`` is used as it is at the samples.
    tolerance_m : float
        Stop halving an interval once its frame origins are this close, m.
    coarse_m : float
        Always halve an interval whose frame origins are farther apart than this, m.

    Returns
    -------
    RefinedMinimum
        The first point in time within :data:`CLEARANCE_TIE_M` of the smallest clearance found.

    Raises
    ------
    LedlibError
        A point between samples out of reach or singular (named with its segment and s), or a
        configuration that jumps (an IK branch change), where no tolerance can be met.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> table = build_case("1")
    >>> low = refine_clearance(table)
    >>> bool(low.link_clearance.min() <= table.clearance.min()), bool(0 <= low.bound_m <= REFINE_TOLERANCE_M / 2)
    (True, True)
    """
    geo = table.geometry
    c_samples = np.asarray(table.link_clearance, dtype=float)
    origins = geo.robot.fkine(table.q)[:, :, :3, 3]
    segment, s = np.asarray(table.segment), np.asarray(table.s, dtype=float)
    n_samples = len(s)
    c_min = c_samples.min(axis=1)
    # intervals between neighbouring samples; the last one of a segment ends at its via point (s = 1)
    same = segment[1:] == segment[:-1]
    seg, sa, sb = segment[:-1], s[:-1], np.where(same, s[1:], 1.0)
    ca, cb, oa, ob = c_min[:-1], c_min[1:], origins[:-1], origins[1:]
    best, lower, evaluations = float(c_min.min()), np.inf, 0
    found = [(segment, s, c_samples, np.arange(n_samples))]
    for _ in range(_MAX_LEVELS):
        gap = np.linalg.norm(ob - oa, axis=-1).max(axis=-1)
        bound = 0.5 * (ca + cb - gap)
        split = (gap > coarse_m) | ((gap > tolerance_m) & (bound < best))
        if not split.all():
            lower = min(lower, float(bound[~split].min()))
        if not split.any():
            break
        seg, sa, sb, ca, cb, oa, ob = (x[split] for x in (seg, sa, sb, ca, cb, oa, ob))
        mid = 0.5 * (sa + sb)
        stuck = np.flatnonzero(~((sa < mid) & (mid < sb)))
        if stuck.size:
            k = int(stuck[0])
            raise LedlibError(f"{geo.where}: segment {_segment_text(geo, int(seg[k]))}: the arm's frame origins jump "
                              f"by {gap[split][k] * 1000:.1f} mm at path fraction s = {mid[k]:.12f} (an IK branch "
                              f"change?), so its clearance cannot be refined to {tolerance_m * 1000:g} mm there")
        cm_links, om = geo.link_clearance(seg, mid)
        cm = cm_links.min(axis=1)
        evaluations += len(mid)
        found.append((seg, mid, cm_links, np.full(len(mid), -1)))
        best = min(best, float(cm.min()))
        seg, sa, sb = np.concatenate([seg, seg]), np.concatenate([sa, mid]), np.concatenate([mid, sb])
        ca, cb = np.concatenate([ca, cm]), np.concatenate([cm, cb])
        oa, ob = np.concatenate([oa, om]), np.concatenate([om, ob])
    else:
        raise LedlibError(f"{geo.where}: the clearance refinement did not reach {tolerance_m * 1000:g} mm "
                          f"in {_MAX_LEVELS} halvings")
    segs, ss, links, sample = (np.concatenate(parts) for parts in zip(*found, strict=True))
    durations = np.diff(table.starts)
    t = np.where(sample >= 0, np.asarray(table.t)[np.maximum(sample, 0)],
                 table.starts[segs] + quintic_inverse(ss) * durations[segs])
    c = links.min(axis=1)
    ties = np.flatnonzero(c <= c.min() + CLEARANCE_TIE_M)
    k = int(ties[np.argmin(t[ties])])  # argmin: the first of equal times, a sample before a point between
    return RefinedMinimum(segment=int(segs[k]), s=float(ss[k]), t_s=float(t[k]), link_clearance=links[k],
                          sample=int(sample[k]) if sample[k] >= 0 else None,
                          bound_m=max(0.0, float(c.min()) - min(float(c.min()), lower)), evaluations=evaluations)
