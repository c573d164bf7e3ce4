"""Where a joint's drive sits, and the transmission between a relocated drive and its joint."""

import math
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class DriveSeat:
    """Where joint ``joint``'s drive sits: on the distal end of link ``on_link`` (0: the base).

    ``assumed_kg`` is the drive mass the lumped model assumes (round 0 of the selection);
    ``housing_kg`` is added to a catalog gear + motor (housing, bearings, encoder, brake: an
    allowance, not a catalog figure); ``transmission_efficiency`` < 1 for a belt or cable stage
    between a relocated drive and its joint (1:1 on the joint coordinate), whose pulleys add
    ``transmission_inertia_kgm2`` on the joint (``I q̈`` to its torque, ``I`` to D_jj) and whose
    ``transmission_stiffness_Nm_per_rad`` is in series with the gear's (inf: rigid).

    >>> DriveSeat(3, 0, 2.6, 0.5, 0.95, 1e-4, 2e4).transmission_stiffness_Nm_per_rad
    20000.0
    """

    joint: int
    on_link: int
    assumed_kg: float
    housing_kg: float
    transmission_efficiency: float = 1.0
    transmission_inertia_kgm2: float = 0.0
    transmission_stiffness_Nm_per_rad: float = math.inf  # noqa: N815 (the unit's symbol)


def series_pairs(pairs, stiffness_Nm_per_rad):
    """``pairs`` (:class:`ledlib.sizing.checks.Pairs`) with each gear's stiffness in series with a
    transmission's (inf: the pairs as they are), for the joint's natural-frequency check.

    >>> from dataclasses import dataclass
    >>> @dataclass(frozen=True)
    ... class P:
    ...     drive: dict
    >>> series_pairs(P({"stiffness_Nm_per_rad": 2e4}), 2e4).drive["stiffness_Nm_per_rad"]
    10000.0
    """
    if math.isinf(stiffness_Nm_per_rad):
        return pairs
    gear = pairs.drive["stiffness_Nm_per_rad"]
    return replace(pairs, drive=pairs.drive | {"stiffness_Nm_per_rad": 1 / (1 / gear + 1 / stiffness_Nm_per_rad)})
