"""The case as text and as CSV: :func:`summary`, :func:`csv_rows`, :func:`write_csv`.
"""

import os
import tempfile
from pathlib import Path

import numpy as np

from .metrics import describe_nearest, min_clearance, tool_peaks, torque_stats
from .table import CASE_TITLES, CSV_COLUMNS


def summary(table):
    """A short text summary: duration, peak |T_i|, tool speed and acceleration, minimum clearance and where.

    A broken tool limit (a short ``move_time_s``) gets its own ``WARNING:`` line.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> print(summary(build_case("2")).splitlines()[0])
    case II (redundant, joint 2 locked 7->9): route 1-2-3-4-5-6-7-9, 714 samples, duration 7.13 s
    >>> print(summary(build_case("2", move_time_s=0.5)).splitlines()[3])
    WARNING: peak tool speed 3.413 m/s at t = 3.96 s exceeds the workcell limit of 0.5 m/s
    """
    stats, where, tool = torque_stats(table), min_clearance(table), tool_peaks(table)
    law = table.time_law
    lines = [f"{CASE_TITLES[table.case]}: route {'-'.join(table.route)}, {len(table.t)} samples, "
             f"duration {stats['duration_s']:.2f} s"]
    lines.append("peak |T| (N·m): " + ", ".join(
        f"T{j + 1} {stats['peak_Nm'][j]:.1f} at {stats['peak_t_s'][j]:.2f} s" for j in range(4)))
    lines.append(f"tool: peak speed {tool['speed_m_s']:.3f} m/s at {tool['speed_t_s']:.2f} s, peak acceleration "
                 f"{tool['acceleration_m_s2']:.3f} m/s² at {tool['acceleration_t_s']:.2f} s (workcell limits "
                 f"{law.max_speed_m_s:g} m/s, {law.max_acceleration_m_s2:g} m/s², segments >= {law.min_segment_s:g} s)")
    lines += [f"WARNING: {text}" for text in tool["warnings"]]
    verdict = "COLLISION" if where["clearance_m"] < 0 else "clear"
    lines.append(f"minimum clearance {where['clearance_m'] * 1000:.1f} mm ({verdict}) at t = {where['t_s']:.2f} s, "
                 f"link {where['link']}, segment {where['segment']} ({describe_nearest(where)})")
    if table.locked.any():
        t_locked = table.t[table.locked]
        lines.append(f"joint 2 locked from {t_locked[0]:.2f} s to {t_locked[-1]:.2f} s at "
                     f"q2 = {np.degrees(table.q[table.locked, 1][0]):.2f} deg; peak holding torque "
                     f"{np.abs(table.T[table.locked, 1]).max():.1f} N·m")
    return "\n".join(lines)


def csv_rows(table):
    """The CSV table as an (N, 43) array in :data:`CSV_COLUMNS` order.

    >>> from ledlib.cases import build_case
    >>> csv_rows(build_case("1")).shape[1] == len(CSV_COLUMNS)
    True
    """
    n = len(table.t)
    rows = np.column_stack([table.t, table.q, table.qd, table.qdd, table.T, table.D.reshape(n, 16),
                            table.h, table.C, table.clearance, table.locked.astype(float)])
    return rows + 0.0  # no "-0" in the file


def _umask():
    """The process umask, read without changing it where Linux allows (``/proc/self/status``).

    Elsewhere it is set and restored at once (``os.umask`` can only be read by setting it).

    >>> 0 <= _umask() <= 0o777
    True
    """
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_csv(table, path):
    """Write the case table as CSV, atomically: a temp file in the same folder, then ``os.replace``.

    An error on the way leaves no new file at ``path`` (an old one stays as it was) and no temp
    file. The file gets the mode a plain ``open()`` would give it (``0o666`` less the umask),
    not the temp file's 0600. Columns: :data:`CSV_COLUMNS`; ``joint2_locked`` is 0 or 1.

    Parameters
    ----------
    table : CaseTable
    path : str or pathlib.Path

    Returns
    -------
    pathlib.Path

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> out = write_csv(build_case("1"), folder / "case1.csv")
    >>> out.read_text().splitlines()[0].split(",")[:3]
    ['t_s', 'q1', 'q2']
    """
    path = Path(path)
    rows = csv_rows(table)
    mode = 0o666 & ~_umask()  # what open() would give a new file; NamedTemporaryFile makes it 0600
    formats = ["%.12g"] * (rows.shape[1] - 1) + ["%d"]
    handle = tempfile.NamedTemporaryFile("w", dir=path.parent, prefix=f".{path.name}.", suffix=".tmp",
                                         delete=False, newline="")
    try:
        with handle:
            np.savetxt(handle, rows, delimiter=",", header=",".join(CSV_COLUMNS), comments="", fmt=formats)
        os.chmod(handle.name, mode)
        os.replace(handle.name, path)
    except BaseException:
        Path(handle.name).unlink(missing_ok=True)
        raise
    return path
