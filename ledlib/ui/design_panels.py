"""Notebook 11's panel: payload, deflection limit, control bandwidth → the proven lightest arm.

**compute** :func:`design_response` (pure: the design problem of a robot file and a space file,
kept per version of the files (:func:`ledlib.files.file_stamp`) and per value, then
:func:`ledlib.design.solve.solve`, stopped after :data:`PANEL_MAX_SECONDS`); **panel** :func:`design_panel`.
A re-solve of the small space takes 1 to 30 s (the problem's build a few seconds more), so the panel
does not follow its sliders live: it solves when its "solve" button is pressed, and says so.
"""

import functools
import html
from dataclasses import dataclass, replace

import ipywidgets

from ..cases.table import DEFAULT_ROBOT, DEFAULT_WORKCELL
from ..errors import LedlibError
from ..files import file_stamp
from ..sizing.catalog import DEFAULT_MATERIALS
from ..sizing.command import DEFAULT_CATALOG
from ..validate import real_number
from .panel import slider

DEFAULT_SPACE = "data/design/paper_arm_space.toml"


@dataclass(frozen=True)
class DesignResponse:
    """The optimum for the panel's values: ``optimum`` (:class:`~ledlib.design.solve.Optimum`), its
    moving mass, kg (inf: no feasible design), the tool's deflection, m, and the summary ``text``."""

    optimum: object
    moving_mass_kg: float
    deflection_m: float
    text: str


def _stamps(*paths):
    return tuple(file_stamp(p) for p in (*paths, DEFAULT_CATALOG, DEFAULT_WORKCELL, DEFAULT_MATERIALS))


@functools.lru_cache(maxsize=4)
def _problem(robot_file, space_file, payload_kg, max_deflection_m, bandwidth_rad_s, stamps):
    from ..design.problem import design_problem
    from ..design.space import load_space
    from ..sizing.catalogs import load_catalogs
    from ..sizing.checks import Rules, pair_table
    from ..sizing.drive_limits import DriveRules
    from ..sizing.structure_file import load_structure
    from ..workcell import load_workcell

    structure = load_structure(robot_file)
    if structure is None:
        raise LedlibError(f"{robot_file}: no [sizing] table to design from")
    structure = replace(structure, payload_kg=payload_kg)
    rules = Rules(drive=DriveRules(bandwidth_rad_s=bandwidth_rad_s))
    return design_problem(structure, load_space(space_file, structure), pair_table(load_catalogs([DEFAULT_CATALOG]),
                                                                                   rules),
                          rules, load_workcell(DEFAULT_WORKCELL), max_deflection_m=max_deflection_m)


def design_problem_for(payload_kg, max_deflection_mm, bandwidth_rad_s, robot_file=DEFAULT_ROBOT,
                       space_file=DEFAULT_SPACE):
    """The :class:`~ledlib.design.problem.DesignProblem` for the panel's values, built once per version of the
    files and per value (payload kg, deflection limit mm, bandwidth rad/s; each checked)."""
    payload = real_number(payload_kg, "payload_kg", "design panel")
    deflection = real_number(max_deflection_mm, "max_deflection_mm", "design panel")
    bandwidth = real_number(bandwidth_rad_s, "bandwidth_rad_s", "design panel")
    if not (0 <= payload <= 100 and 0 < deflection <= 1000 and 0 < bandwidth <= 1e5):
        raise LedlibError(f"design panel: payload {payload:g} kg (0..100), deflection limit {deflection:g} mm "
                          f"(above 0, at most 1000), bandwidth {bandwidth:g} rad/s (above 0, at most 1e5)")
    return _problem(robot_file, space_file, payload, deflection / 1000, bandwidth, _stamps(robot_file, space_file))

#: Boxes a panel's solve bounds at most, and its seconds at most (a box takes 1 to 40 ms, the most where tight
#: limits need stiffer gears: a student waits half a minute at worst, then reads "not proven"); the small space's
#: optimum at 3 mm needs 37 to 1,500 boxes from 0 to 5 kg.
PANEL_MAX_BOXES = 5_000
PANEL_MAX_SECONDS = 30.0


def design_response(payload_kg=0.0, max_deflection_mm=3.0, bandwidth_rad_s=20.0, robot_file=DEFAULT_ROBOT,
                    space_file=DEFAULT_SPACE):
    """The proven lightest design of ``space_file`` for a payload, kg, a deflection limit, mm, and a
    control bandwidth, rad/s (the arm and its joints must ring above 3 × it).

    Returns
    -------
    DesignResponse

    Examples
    --------
    >>> r = design_response(space_file="data/robots/paper_arm.toml")   # no [design] table there
    Traceback (most recent call last):
    ledlib.errors.LedlibError: data/robots/paper_arm.toml: no [design] table
    """
    from ..design.solve import evaluate_optimum, solve

    problem = design_problem_for(payload_kg, max_deflection_mm, bandwidth_rad_s, robot_file, space_file)
    found = solve(problem, max_boxes=PANEL_MAX_BOXES, max_seconds=PANEL_MAX_SECONDS)
    if found.design is None:
        return DesignResponse(found, float("inf"), float("nan"), (
            "no feasible design in" if found.proven else f"no feasible design found within {found.boxes:,} "
            f"boxes and {found.seconds:.0f} s (not proven infeasible; python -m ledlib design --max-boxes searches "
            "on) in")
            + f" {problem.space.source} at payload {payload_kg:g} kg, {max_deflection_mm:g} mm, "
            f"{bandwidth_rad_s:g} rad/s")
    e = evaluate_optimum(problem, found)
    options = [t.options[k] for t, k in zip(problem.tables, found.design[:problem.n], strict=True)]
    _, lengths, placements = (part[0] for part in problem.split([found.design]))
    links = "; ".join(f"link {i + 1} {o.material} {o.section.describe()}, {problem.space.lengths_m[i][k]:g} m"
                      for i, (o, k) in enumerate(zip(options, lengths, strict=True)))
    on_base = [j + 1 for j, (names, k) in enumerate(zip(problem.space.placements, placements, strict=True))
               if names[k] == "base"]
    gears = [f"joint {j + 1} {k:,.0f} N·m/rad" for j, k in enumerate(found.gear_levels) if k > 0]
    text = (f"moving mass {e.moving_mass_kg[0]:.3f} kg, tool deflection {e.deflection_m[0] * 1000:.3f} mm "
            f"({'proven' if found.proven else 'not proven'}; {found.boxes:,} boxes, {found.seconds:.1f} s): {links}"
            + (f"; drives on the base: {', '.join(map(str, on_base))}" if on_base else "")
            + (f"; gears at least: {', '.join(gears)}" if gears else ""))
    return DesignResponse(found, float(e.moving_mass_kg[0]), float(e.deflection_m[0]), text)


def design_panel(space_file=DEFAULT_SPACE, robot_file=DEFAULT_ROBOT):
    """Sliders for payload, deflection limit and bandwidth, a "solve" button and the answer's line.

    >>> panel = design_panel()
    >>> [c.description for c in panel.children[0].children], panel.children[1].description
    (['payload (kg)', 'deflection limit (mm)', 'bandwidth (rad/s)'], 'solve')
    """
    controls = [slider("payload", 0.0, 0.0, 5.0, 0.25, "kg"), slider("deflection limit", 3.0, 0.5, 10.0, 0.5, "mm"),
                slider("bandwidth", 20.0, 5.0, 60.0, 5.0, "rad/s")]
    button = ipywidgets.Button(description="solve", tooltip="a loaded solve takes up to half a minute")
    answer = ipywidgets.HTML("press solve: a loaded re-solve takes up to half a minute, so it is not live")

    def solve_now(_):  # HTML, escaped: a long answer wraps (a Label cuts it at the panel's edge)
        answer.value = "solving ..."
        try:
            answer.value = html.escape(design_response(*(c.value for c in controls), robot_file, space_file).text)
        except LedlibError as err:
            answer.value = html.escape(str(err))

    button.on_click(solve_now)
    return ipywidgets.VBox([ipywidgets.HBox(controls), button, answer])
