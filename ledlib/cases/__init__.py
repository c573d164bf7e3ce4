"""Paper section 5: case I (7-P-9), case II (joint 2 locked, 7->9) and the colliding direct move.

Every case is the same route (``data/workcell.toml``): from point 1 at rest through the common
points to 7, then the case-specific part to 9, each segment a straight line in the horizontal
working plane with the quintic time law (:mod:`ledlib.workcell.trajectory`):

* ``"1"`` — case I, non-redundant: all four joints, tool pitch held (pointing down), round the
  obstacle 7 → P → 9 (paper Fig. 4, torques Figs. 6–15).
* ``"2"`` — case II, redundant: joint 2 is locked on arrival at 7 and released at 9; joints 1, 3,
  4 take the tool straight 7 → 9 and the tool pitch varies (Fig. 3, Figs. 16–27). While locked,
  q̇2 = q̈2 = 0 exactly and T2 is the torque the lock (brake) must hold.
* ``"direct"`` — all joints straight 7 → 9: link 2 strikes the obstacle (Fig. 5).

Each sample carries the full dynamics ``T = D(q) q̈ + h(q, q̇) + C(q)`` (paper eq 4; **C is
gravity**, h Coriolis and centrifugal) and the clearance to the obstacle. The layer is cut by
job: :mod:`~ledlib.cases.table` (the sampled case), :mod:`~ledlib.cases.timing` (its
durations, refused when too fast to sample), :mod:`~ledlib.cases.build` (making it),
:mod:`~ledlib.cases.refine` (the minimum clearance between samples),
:mod:`~ledlib.cases.metrics` (what its numbers mean, as typed results) and
:mod:`~ledlib.cases.report` (text, CSV). What only the paper's arm can do, its closed-form IK,
lives in :mod:`ledlib.paper.ik`; everything else takes the number of joints from the robot.
The command line is ``python -m ledlib case`` (:mod:`ledlib.cli`).
"""

from .build import build_case, paper_case, route_durations
from .metrics import (
                      Clearance,
                      ToolPeaks,
                      TorqueStats,
                      describe_nearest,
                      min_clearance,
                      nearest_point,
                      tool_peaks,
                      torque_stats,
)
from .report import csv_rows, summary, write_csv
from .table import CASE_TITLES, CSV_COLUMNS, DEFAULT_ROBOT, DEFAULT_WORKCELL, CaseTable, csv_columns

__all__ = ["CASE_TITLES", "CSV_COLUMNS", "DEFAULT_ROBOT", "DEFAULT_WORKCELL", "CaseTable", "Clearance", "ToolPeaks",
           "TorqueStats", "build_case", "csv_columns", "csv_rows", "describe_nearest", "min_clearance", "nearest_point",
           "paper_case", "route_durations", "summary", "tool_peaks", "torque_stats", "write_csv"]
