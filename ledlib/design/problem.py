"""The arm's design problem as arrays: options sorted, load columns per geometry, the catalog's pairs.

A design is V = 3 n indices: per link its section option (the space's options of that link
sorted by mass per metre, lightest first), its length (ascending) and per joint its drive
placement (``"joint"`` then ``"base"``); its drives are the catalog's pairs that make it lightest,
found over each joint's gear stiffness level (:mod:`ledlib.design.levels`; for the energy objective,
over every drive set of the catalog: :mod:`ledlib.design.energy`). :class:`DesignProblem` holds what every evaluation
needs and is picklable (arrays and frozen records; no open files), so a Dask worker can bound
boxes of it. The expensive part — the duty cycles on a geometry, their load columns Y_k
(:func:`ledlib.sizing.model.load_columns`) and root-moment columns
(:func:`ledlib.design.loads.moment_columns`) — is computed once per length combination.

The structural checks follow :mod:`ledlib.design.structural` on the paper's structure: link 1
a vertical column on joint 1, links 2..n a pitch chain. The tool's deflection and the lowest
natural frequency take the pitch chain stretched out; the frozen bodies on a link are lumped
at its distal end (conservative for both).
"""

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..cases import build_case
from ..errors import LedlibError
from ..sizing.checks import Rules
from ..sizing.drive_limits import DriveRules
from ..sizing.model import load_columns
from ..sizing.seats import series_pairs
from ..sizing.trajectory import trajectory_from_case
from ..workcell import load_workcell
from .blocks import cycle_blocks
from .loads import moment_columns
from .structural import reach_margin_m, tube_properties, wall_margin
from .tables import load_strengths

G_M_S2 = 9.81
#: The tool's static deflection allowed by default, m (an assumption: a small handling arm's
#: repeatability budget is a few tenths of a millimetre; the static sag is calibrated out up to
#: what changes with the payload, so 3 mm; the paper's arm as given sags 2.3 mm).
MAX_DEFLECTION_M = 3e-3
OBJECTIVES = ("mass", "energy")


@dataclass(frozen=True)
class Geometry:
    """One length combination: its structure, duty cycles, load and moment columns, reach (m)."""

    structure: object
    trajectories: tuple
    columns: tuple
    moments: tuple
    reach_m: float
    why: str = ""
    blocks: tuple = ()


@dataclass(frozen=True)
class OptionTable:
    """One link's options in search order, each array (n_options,): mass per metre kg/m, E I N·m²,
    the stress factors (SF / (Z Y) about both axes, SF·shear/Y per N·m of torque, SF·shear over the shear
    strength, 0 where von Mises covers shear), the wall-slenderness margin (NaN: unknown)."""

    options: tuple
    mass_per_m: np.ndarray
    bending_stiffness_Nm2: np.ndarray  # noqa: N815 (the unit's symbol)
    stress_factors: np.ndarray  # (4, n_options)
    wall_margin: np.ndarray
    props: object
    yield_Pa: np.ndarray  # noqa: N815 (the unit's symbol)
    shear_Pa: np.ndarray  # noqa: N815 (the unit's symbol)
    ranges: dict  # range tables of the stress factors (0..3), E I ("EI"), and "wall_ok" prefix counts


@dataclass(frozen=True)
class DesignProblem:
    """Everything an evaluation or a bound needs (see the module text); build with :func:`design_problem`."""

    structure: object
    space: object
    rules: object
    pairs: tuple            # per joint, per placement: Pairs (a belt's compliance in series with the gear)
    tables: tuple           # per link: OptionTable
    geometry: dict          # length indices (n,) -> Geometry
    objective: str
    max_deflection_m: float
    frequency_rad_s: float  # required lowest natural frequency of the arm: multiple x bandwidth
    housing_kg: np.ndarray
    stiffness_Nm_per_rad: np.ndarray  # noqa: N815 (the unit's symbol): each pair's gear, (P,)
    gear_levels: bool = True  # a design's drives may be other than its lightest (else the lightest alone)

    @property
    def stiffer_gears(self):
        """Whether each design's drives are the lightest over its joints' gear stiffness levels
        (:func:`ledlib.design.levels.lightest_over_levels`), not the lightest drives alone: for the mass objective
        (a stiffer, heavier gear can pass the deflection or frequency check)."""
        return self.gear_levels and self.objective == "mass"

    @property
    def every_drive_set(self):
        """Whether the energy objective ranges over every drive set of the catalog (:mod:`ledlib.design.energy`),
        not each design's lightest drives alone."""
        return self.gear_levels and self.objective == "energy"

    @property
    def n(self):
        """Links (= joints)."""
        return self.structure.n

    @property
    def sizes(self):
        """Choices per variable: options per link, lengths per link, placements per joint.

        >>> from ledlib.sizing import load_structure
        >>> from ledlib.design.space import space_from_dict
        >>> p = design_problem(load_structure(), space_from_dict({}, load_structure()))
        >>> p.sizes
        (1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1)
        """
        return (*(len(t.options) for t in self.tables), *(len(v) for v in self.space.lengths_m),
                *(len(p) for p in self.space.placements))

    def split(self, designs):
        """(options, lengths, placements) index arrays (C, n) each of designs (C, 3n)."""
        d = np.atleast_2d(np.asarray(designs, dtype=int))
        n = self.n
        return d[:, :n], d[:, n:2 * n], d[:, 2 * n:]

    def base(self, placements):
        """Whether each joint's drive is on the base by belt (C, n) for placement indices (C, n)."""
        names = np.array([[p == "base" for p in (*ps, "joint")][:2] for ps in self.space.placements])  # (n, 2)
        return names[np.arange(self.n)[None, :], placements]


def range_table(values, op):
    """A sparse table of ``values`` (n,) for :func:`range_query` (``op`` np.minimum or np.maximum).

    >>> t = range_table(np.array([3.0, 1.0, 4.0, 1.5]), np.minimum)
    >>> range_query(t, np.array([0, 2]), np.array([1, 3]), np.minimum).tolist()
    [1.0, 1.5]
    """
    table = [np.asarray(values, dtype=float)]
    while 2 ** len(table) <= len(table[0]):
        half = 2 ** (len(table) - 1)
        table.append(op(table[-1][:-half], table[-1][half:]))
    return table


def range_query(table, lo, hi, op):
    """``op`` over ``values[lo..hi]`` (inclusive) for index arrays lo, hi."""
    k = np.floor(np.log2(hi - lo + 1)).astype(int)
    out = np.empty(len(lo))
    for level in np.unique(k):
        at = k == level
        out[at] = op(table[level][lo[at]], table[level][hi[at] - 2 ** level + 1])
    return out



def _option_table(options, materials, strengths, safety):
    dims = [o.section.dims_m for o in options]
    rnd = np.array([o.section.kind == "round_tube" for o in options])
    w = np.array([d.get("width_m", d.get("outer_diameter_m", 0.0)) for d in dims])
    h = np.array([d.get("height_m", d.get("outer_diameter_m", 0.0)) for d in dims])
    t = np.array([d["wall_m"] for d in dims])
    props = tube_properties(w, h, t, rnd)
    mat = [materials[o.material] for o in options]
    st = [strengths[o.material] for o in options]
    rho = np.array([m.density_kg_m3 for m in mat])
    E = np.array([m.elastic_modulus_Pa for m in mat])
    Y = np.array([s.yield_strength_Pa for s in st])
    S = np.array([s.shear_strength_Pa for s in st])
    mass_per_m = rho * props.area_m2
    order = np.argsort(mass_per_m, kind="stable")
    # a round tube's σ = |M| / Z with |M| = hypot(M_h, M_l) >= (M_h + M_l) / √2: its factors for a lower bound
    scale = np.where(rnd, 1 / math.sqrt(2), 1.0)
    factors = np.stack([safety * scale / (props.section_modulus_m3 * Y),
                        safety * scale / (props.lateral_section_modulus_m3 * Y),
                        safety * props.shear_stress_per_Nm / Y,
                        np.where(np.isnan(S), 0.0, safety * props.shear_stress_per_Nm / np.where(np.isnan(S), 1, S))])
    walls = wall_margin(w, h, t, rnd, np.array([s.box_c_over_t_max for s in st]),
                        np.array([s.round_d_over_t_max for s in st]))
    take = {f: getattr(props, f)[order] for f in props.__dataclass_fields__}
    EI, factors, walls = (E * props.second_moment_m4)[order], factors[:, order], walls[order]
    ranges = {k: range_table(factors[k], np.minimum) for k in range(4)} | {
        "EI": range_table(EI, np.maximum), "wall_ok": np.r_[0, np.cumsum(~(walls < 0))]}
    return OptionTable(tuple(options[k] for k in order), mass_per_m[order], EI, factors, walls, type(props)(**take),
                       Y[order], S[order], ranges)


def _geometry(structure, lengths, workcell, move_time_s, duty_cycles):
    s = structure.with_lengths(lengths)
    d1, *pitch = lengths
    reach = float(reach_margin_m([[d1, *pitch]], np.array([p for p in workcell.points.values()]),
                                 workcell.tool_pitch_rad)[0]) if structure.n == 4 and duty_cycles is None else math.inf
    try:
        cycles = tuple(trajectory_from_case(build_case(c, s.robot, workcell, move_time_s)) for c in ("1", "2")) if (
            duty_cycles is None) else tuple(duty_cycles(s.robot))
    except LedlibError as err:
        return Geometry(s, (), (), (), min(reach, -1e-9), f"the duty cycles cannot be built: {err}")
    columns, moments = tuple(load_columns(s, c) for c in cycles), tuple(moment_columns(s, c) for c in cycles)
    return Geometry(s, cycles, columns, moments, reach, "", tuple(map(cycle_blocks, cycles, columns, moments)))


def design_problem(structure, space, pairs=None, rules=None, workcell=None, move_time_s=None, objective="mass",
                   max_deflection_m=MAX_DEFLECTION_M, materials="data/materials.csv", duty_cycles=None):
    """The :class:`DesignProblem` of a sizing ``structure`` and its design ``space``.

    Parameters
    ----------
    structure : ledlib.sizing.structure.Structure
        With its payload; its sections, lengths and seats are the space's defaults.
    space : ledlib.design.space.DesignSpace
    pairs : ledlib.sizing.checks.Pairs, optional
        The catalog's pairs (:func:`ledlib.sizing.selection.selectable` is applied); default
        ``data/actuators``.
    rules : ledlib.sizing.checks.Rules, optional
        Its drive rules' bandwidth and multiple also set the arm's frequency requirement; its
        torque safety factor is the stress safety factor.
    workcell : Workcell, optional
    move_time_s : float, optional
    objective : {"mass", "energy"}
    max_deflection_m : float
    duty_cycles : callable, optional
        ``duty_cycles(robot) -> sequence of Trajectory``: the cycles on each length combination's arm
        (a task's IK per geometry; joint-space cycles the same for all); one that raises a
        :class:`LedlibError` makes the geometry infeasible. Default: the paper's cases 1 and 2 in
        ``workcell``, with the reach of its points checked (other cycles reach where they go).

    Examples
    --------
    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.space import load_space
    >>> s = load_structure()
    >>> p = design_problem(s, load_space("data/design/paper_arm_space.toml", s))
    >>> p.sizes, len(p.geometry)
    ((151, 151, 151, 151, 1, 3, 3, 1, 1, 1, 2, 2), 9)
    >>> p.tables[0].options[0].label, round(float(p.tables[0].mass_per_m[0]), 3)     # the lightest per metre
    ('continuous', 0.486)
    """
    from ..sizing.catalog import load_materials
    from ..sizing.catalogs import load_catalogs
    from ..sizing.checks import pair_table
    from ..sizing.selection import selectable

    if objective not in OBJECTIVES:
        raise LedlibError(f"objective {objective!r} is not one of {', '.join(OBJECTIVES)}")
    rules = rules or Rules()
    drive_rules = rules.drive if isinstance(rules.drive, DriveRules) else DriveRules()
    pairs = selectable(pairs if pairs is not None else pair_table(load_catalogs(["data/actuators"]), rules), rules)
    known, strengths = load_materials(materials), load_strengths(materials=materials)
    tables = tuple(_option_table(list(o), known, strengths, rules.torque_safety) for o in space.options)
    workcell = workcell or load_workcell()
    geometry = {index: _geometry(structure, [space.lengths_m[i][k] for i, k in enumerate(index)], workcell,
                                 move_time_s, duty_cycles)
                for index in itertools.product(*(range(len(v)) for v in space.lengths_m))}
    joint_pairs = tuple(tuple(series_pairs(pairs, belt.stiffness_Nm_per_rad if p == "base" else math.inf)
                              for p in placements)
                        for placements, belt in zip(space.placements, space.belts, strict=True))
    return DesignProblem(structure, space, rules, joint_pairs, tables, geometry, objective, float(max_deflection_m),
                         drive_rules.frequency_multiple * drive_rules.bandwidth_rad_s,
                         np.array([d.housing_kg for d in structure.drives]), pairs.drive["stiffness_Nm_per_rad"])
