"""Collision geometry is made of **capsules** (a segment with a radius): link i is the segment
from the origin of frame i−1 to the origin of frame i (exact for the paper arm, whose DH rows
have either ``a_i`` or ``d_i`` zero), swollen by its radius; the obstacle is a capsule too (a
sphere when both ends coincide). The clearance of a link is the distance between the two
segments minus both radii: negative means they overlap.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import LedlibError


def segment_distance(p0, p1, q0, q1):
    """Shortest distance between segments p0–p1 and q0–q1, batched by broadcasting.

    Parameters
    ----------
    p0, p1, q0, q1 : array_like, (..., 3)
        Segment end points, m; leading shapes broadcast together. A segment whose ends
        coincide is a point.

    Returns
    -------
    distance : numpy.ndarray, (...)
        m.
    s, t : numpy.ndarray, (...)
        Where the closest points are: ``p0 + s (p1 − p0)`` and ``q0 + t (q1 − q0)``, 0..1.

    Examples
    --------
    >>> d, s, t = segment_distance([0, 0, 0], [1, 0, 0], [0.5, -1, 1], [0.5, 1, 1])
    >>> float(d), float(s), float(t)
    (1.0, 0.5, 0.5)
    >>> float(segment_distance([0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0])[0])  # collinear, apart
    1.0
    """
    p0, p1, q0, q1 = (np.asarray(x, dtype=float) for x in (p0, p1, q0, q1))
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("...i,...i", d1, d1)
    e = np.einsum("...i,...i", d2, d2)
    f = np.einsum("...i,...i", d2, r)
    c = np.einsum("...i,...i", d1, r)
    b = np.einsum("...i,...i", d1, d2)
    a, b, c, e, f = np.broadcast_arrays(a, b, c, e, f)
    tiny = 1e-15
    point_p, point_q = a <= tiny, e <= tiny
    safe_a, safe_e = np.where(point_p, 1.0, a), np.where(point_q, 1.0, e)
    denom = a * e - b * b
    parallel = denom <= 1e-12 * np.maximum(a * e, tiny)
    s = np.where(parallel, 0.0, np.clip((b * f - c * e) / np.where(parallel, 1.0, denom), 0.0, 1.0))
    t = (b * s + f) / safe_e
    s = np.where(t < 0, np.clip(-c / safe_a, 0.0, 1.0), np.where(t > 1, np.clip((b - c) / safe_a, 0.0, 1.0), s))
    t = np.clip(t, 0.0, 1.0)
    # degenerate segments (points)
    s = np.where(point_p, 0.0, np.where(point_q, np.clip(-c / safe_a, 0.0, 1.0), s))
    t = np.where(point_q, 0.0, np.where(point_p, np.clip(f / safe_e, 0.0, 1.0), t))
    gap = p0 + s[..., None] * d1 - (q0 + t[..., None] * d2)
    return np.sqrt(np.einsum("...i,...i", gap, gap)), s, t


def link_segments(frames):
    """Link i as the segment from frame i−1's origin to frame i's origin.

    Parameters
    ----------
    frames : array_like, (L + 1, 4, 4) or (N, L + 1, 4, 4)
        ``robot.fkine(q)``.

    Returns
    -------
    starts, ends : numpy.ndarray, (L, 3) or (N, L, 3)
        m, base frame; index i−1 is link i.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> starts, ends = link_segments(paper_arm().fkine([0, 0, 0, 0]))
    >>> ends.round(3).tolist()
    [[0.0, 0.0, 0.4], [0.4, 0.0, 0.4], [0.75, 0.0, 0.4], [0.9, 0.0, 0.4]]
    """
    origins = np.asarray(frames, dtype=float)[..., :3, 3]
    return origins[..., :-1, :], origins[..., 1:, :]


@dataclass(frozen=True)
class Obstacle:
    """A capsule: the segment ``start``–``end`` (m, base frame) swollen by ``radius`` (m).

    Examples
    --------
    >>> Obstacle("post", (0, 0, 0), (0, 0, 1), 0.1).length
    1.0
    """

    name: str
    start: tuple
    end: tuple
    radius: float

    @property
    def length(self):
        """Length of the axis segment, m.

        >>> Obstacle("ball", (0, 0, 1), (0, 0, 1), 0.1).length
        0.0
        """
        return float(np.linalg.norm(np.subtract(self.end, self.start)))


def clearance(frames, link_radii, obstacle):
    """Clearance of every link to the obstacle: segment distance minus both radii.

    Parameters
    ----------
    frames : array_like, (L + 1, 4, 4) or (N, L + 1, 4, 4)
        ``robot.fkine(q)``.
    link_radii : array_like, (L,)
        Capsule radius of each link, m.
    obstacle : Obstacle

    Returns
    -------
    numpy.ndarray, (L,) or (N, L)
        m; negative where a link overlaps the obstacle. Column i−1 is link i.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> post = Obstacle("post", (0.2, 0.0, 0.55), (0.2, 0.0, 0.9), 0.05)  # 0.15 m above link 2
    >>> clearance(paper_arm().fkine([0, 0, 0, 0]), [0.05, 0.05, 0.04, 0.03], post).round(3).tolist()
    [0.15, 0.05, 0.16, 0.49]
    """
    starts, ends = link_segments(frames)
    radii = np.asarray(link_radii, dtype=float)
    if radii.shape != starts.shape[-2:-1]:
        raise LedlibError(f"clearance: {radii.size} link radii given for {starts.shape[-2]} links")
    distance, _, _ = segment_distance(starts, ends, np.asarray(obstacle.start, float), np.asarray(obstacle.end, float))
    return distance - radii - obstacle.radius
