"""A duty cycle in blocks of consecutive samples, for bounds: per block the least and greatest of each column.

The bound of a box (:mod:`ledlib.design.bound`) needs, per sample, an interval of each joint
torque ``Σ θ_k Y_k(t)`` over the box's masses θ_k ∈ [lo_k, hi_k] (θ ≥ 0). Over a block of
samples, ``Y_k(t)`` lies in ``[min_b Y_k, max_b Y_k]``, so every sample's torque lies in
``[Σ_k min(lo_k min Y_k, hi_k min Y_k), Σ_k max(lo_k max Y_k, hi_k max Y_k)]``: one interval holds for the
whole block. Every figure a check needs is then bounded through the blocks' sums of the time
weights (``w``, and ``w |q̇|`` for the cube-mean torque): a peak by the largest block bound, an
integral of a power of |T| by the block bounds times the block's weights. Eight samples a block
make the bound's time series eight times shorter, and the bound a little looser.

The energy's bound keeps every sample's power columns ``w_t q̇_t Y_k(t)`` instead (the positive part
of a block's power is not linear in θ, and a bound of it by the block's ranges is loose where the
power changes sign): each sample's least power over the box is exact in θ, and costs little.
"""

from dataclasses import dataclass

import numpy as np

from ..sizing.duty import time_weights
from ..sizing.selection import RPM_PER_RAD_S

#: Samples per block.
BLOCK = 8


@dataclass(frozen=True)
class CycleBlocks:
    """One cycle in blocks (nb of them): column ranges, the weights, q̈ and sign q̇ ranges, holds, speeds.

    ``torque``, ``inertia``, ``moment``: (min, max) pairs of (nb, n, K) and (nb, n, 3, K) arrays;
    ``w`` (nb,) and ``wqd`` (nb, n) the blocks' sums of w and w |q̇| (``total_w``, ``total_wqd`` (n,)
    over the cycle); ``qdd`` and ``sign`` (min, max) of (nb, n); ``hold`` (nb, n) any sample held;
    ``max_speed_rpm``, ``average_speed_rpm`` (n,): as :func:`ledlib.sizing.selection.joint_load` has them;
    ``work`` (N, n, K) each sample's ``w q̇ Y_k``, J per unit θ_k, and ``inertia_work`` (N, n) its ``w q̇ q̈``
    (a belt's pulley inertia times it is its work).
    """

    torque: tuple
    inertia: tuple
    moment: tuple
    w: np.ndarray
    wqd: np.ndarray
    total_w: float
    total_wqd: np.ndarray
    qdd: tuple
    sign: tuple
    hold: np.ndarray
    max_speed_rpm: np.ndarray
    average_speed_rpm: np.ndarray
    work: np.ndarray
    inertia_work: np.ndarray


def _ranges(x, size):
    """(min, max) over blocks of ``size`` along the first axis."""
    starts = np.arange(0, len(x), size)
    return np.minimum.reduceat(x, starts, axis=0), np.maximum.reduceat(x, starts, axis=0)


def cycle_blocks(trajectory, columns, moments, size=BLOCK):
    """The :class:`CycleBlocks` of ``trajectory`` with its load columns and moment columns.

    >>> from ledlib.sizing.model import LoadColumns
    >>> from ledlib.design.loads import MomentColumns
    >>> from ledlib.sizing.trajectory import Trajectory
    >>> t = np.linspace(0.0, 1.0, 11)[:, None]
    >>> cycle = Trajectory("c", t[:, 0], t, 1 + 0 * t, 0 * t, np.zeros(t.shape, bool))
    >>> Y = LoadColumns(("a",), t[:, :, None], 0 * t[:, :, None])
    >>> b = cycle_blocks(cycle, Y, MomentColumns(("a",), np.zeros((11, 1, 3, 1))), size=4)
    >>> b.torque[0][:, 0, 0].tolist(), b.torque[1][:, 0, 0].round(9).tolist(), b.w.round(3).tolist()
    ([0.0, 0.4, 0.8], [0.3, 0.7, 1.0], [0.35, 0.4, 0.25])
    >>> b.work[:4, 0, 0].round(3).tolist()
    [0.0, 0.01, 0.02, 0.03]
    """
    w = time_weights(trajectory.t_s)
    qd = trajectory.qd
    starts = np.arange(0, len(w), size)
    wqd = w[:, None] * np.abs(qd)
    return CycleBlocks(_ranges(columns.torque_Nm, size), _ranges(columns.inertia_kgm2, size),
                       _ranges(moments.moment_Nm, size), np.add.reduceat(w, starts), np.add.reduceat(wqd, starts),
                       float(w.sum()), wqd.sum(axis=0), _ranges(trajectory.qdd, size),
                       _ranges(np.sign(qd), size), np.logical_or.reduceat(trajectory.holding, starts, axis=0),
                       np.abs(qd).max(axis=0) * RPM_PER_RAD_S, wqd.sum(axis=0) / w.sum() * RPM_PER_RAD_S,
                       (w[:, None] * qd)[:, :, None] * columns.torque_Nm, w[:, None] * qd * trajectory.qdd)
