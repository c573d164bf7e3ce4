"""The case as text and as CSV: :func:`summary`, :func:`csv_rows`, :func:`write_csv`.
"""


import numpy as np

from ..amounts import amount
from .metrics import describe_nearest, min_clearance, tool_peaks, torque_stats
from .table import CASE_TITLES, csv_columns


def summary(table):
    """A short text summary: duration, peak |T_i|, tool speed and acceleration, minimum clearance and where.

    A broken tool limit (a short ``move_time_s``) gets its own ``WARNING:`` line.

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> print(summary(build_case("2")).splitlines()[0])
    case II (redundant, joint 2 locked 7->9): route 1-2-3-4-5-6-7-9, 714 samples, duration 7.13 s
    >>> print(summary(build_case("2")).splitlines()[2])
    peak |T| from 7 to 9 (N·m): T1 1.4, T2 35.6, T3 8.3, T4 0.9
    >>> print(summary(build_case("2", move_time_s=0.5)).splitlines()[4])
    WARNING: peak tool speed 3.413 m/s at t = 3.96 s exceeds the workcell limit of 0.5 m/s
    """
    stats, where, tool = torque_stats(table), min_clearance(table), tool_peaks(table)
    law = table.time_law
    lines = [f"{CASE_TITLES[table.case]}: route {'-'.join(table.route)}, {len(table.t)} samples, "
             f"duration {stats.duration_s:.2f} s"]
    lines.append("peak |T| (N·m): " + ", ".join(
        f"T{j + 1} {amount(stats.peak_Nm[j])} at {stats.peak_t_s[j]:.2f} s" for j in range(table.n)))
    part = torque_stats(table, "case")  # where the cases differ: the whole-route peaks are shared
    first, last = (table.route[int(np.argmin(np.abs(table.starts - t)))] for t in table.case_span)
    lines.append(f"peak |T| from {first} to {last} (N·m): " + ", ".join(
        f"T{j + 1} {amount(part.peak_Nm[j])}" for j in range(table.n)))
    lines.append(f"tool: peak speed {tool.speed_m_s:.3f} m/s at {tool.speed_t_s:.2f} s, peak acceleration "
                 f"{tool.acceleration_m_s2:.3f} m/s² at {tool.acceleration_t_s:.2f} s (workcell limits "
                 f"{law.max_speed_m_s:g} m/s, {law.max_acceleration_m_s2:g} m/s², segments >= {law.min_segment_s:g} s)")
    lines += [f"WARNING: {text}" for text in tool.warnings]
    if table.held_joints:
        rows = table.span_rows()
        held = [f"T{j} {amount(np.abs(T).max(), 3)} ({amount(np.abs(T[rows]).max(), 3)} from {first} to {last}) "
                f"at q{j} = {np.degrees(at):.1f} deg"
                for j, T, at in zip(table.held_joints, table.T_held.T, table.q_held, strict=True)]
        lines.append("frozen joints hold, peak |T| (N·m): " + "; ".join(held))
    verdict = "COLLISION" if where.clearance_m < 0 else "clear"
    lines.append(f"minimum clearance {where.clearance_m * 1000:.1f} mm ({verdict}) at t = {where.t_s:.2f} s, "
                 f"link {where.link}, segment {where.segment} ({describe_nearest(where)})")
    if table.locked.any():
        t_locked = table.t[table.locked]
        lines.append(f"joint 2 locked from {t_locked[0]:.2f} s to {t_locked[-1]:.2f} s at "
                     f"q2 = {np.degrees(table.q[table.locked, 1][0]):.2f} deg; peak holding torque "
                     f"{amount(np.abs(table.T[table.locked, 1]).max())} N·m")
    return "\n".join(lines)


def csv_rows(table):
    """The CSV table as an (N, 6n + n² + 3 + 2k) array in ``csv_columns(table.n, table.held_joints)`` order.

    :data:`CSV_COLUMNS` for the paper's arm: four moving joints, joints 5 and 6 frozen.

    >>> from ledlib.cases import build_case
    >>> from ledlib.cases.table import CSV_COLUMNS, csv_columns
    >>> csv_rows(build_case("1")).shape[1] == len(csv_columns(4, (5, 6))) == len(CSV_COLUMNS)
    True
    """
    n = len(table.t)
    rows = np.column_stack([table.t, table.q, table.qd, table.qdd, table.T, table.D.reshape(n, table.n ** 2),
                            table.h, table.C, table.clearance, table.locked.astype(float),
                            np.tile(table.q_held, (n, 1)), table.T_held])
    return rows + 0.0  # no "-0" in the file


def write_csv(table, path):
    """Write the case table as CSV without damaging what is at ``path``.

    Through :func:`ledlib.outputs.write_text_safely`: a file is written atomically (a temp file in
    the same folder, then ``os.replace``), so an error or an interrupt on the way leaves no new
    file at ``path`` (an old one stays as it was) and no temp file; a new file gets the mode a
    plain ``open()`` would give it (``0o666`` less the umask), not the temp file's 0600. A
    symbolic link is followed (it stays a link), a character device or FIFO (``/dev/null``) is
    written straight through, and a text stream (``sys.stdout``) is written to as it is.
    Columns: ``csv_columns(table.n, table.held_joints)`` (:data:`CSV_COLUMNS` for the paper's
    arm); ``joint2_locked`` is 0 or 1.

    Parameters
    ----------
    table : CaseTable
    path : str, pathlib.Path or text stream
        A path is checked first (:func:`ledlib.outputs.check_output_path`: a directory or a
        missing folder is a :class:`~ledlib.errors.LedlibError`).

    Returns
    -------
    pathlib.Path or text stream
        ``path`` (as a ``Path`` unless it is a stream).

    Examples
    --------
    >>> from ledlib.cases import build_case
    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> table = build_case("1")
    >>> out = write_csv(table, folder / "case1.csv")
    >>> out.read_text().splitlines()[0].split(",")[:3]
    ['t_s', 'q1', 'q2']
    >>> import io
    >>> len(write_csv(table, io.StringIO()).getvalue().splitlines()) == len(table.t) + 1
    True
    """
    from ..outputs import write_text_safely

    rows = csv_rows(table)
    columns = csv_columns(table.n, table.held_joints)
    formats = ["%d" if name == "joint2_locked" else "%.12g" for name in columns]

    def save(handle):
        np.savetxt(handle, rows, delimiter=",", header=",".join(columns), comments="", fmt=formats)

    if hasattr(path, "write"):
        save(path)
        return path
    return write_text_safely(path, save)
