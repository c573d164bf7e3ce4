"""The exact evaluation of designs: the sizing's own drive selection with its mass loop, then the
structural checks; the objective (moving mass, or energy per cycle) and every margin.

Per design the joint torques are ``Σ_k θ_k Y_k`` (:mod:`ledlib.sizing.model`) with θ the body
masses: the tubes (density × area × length of the link's option), the drives seated on the links
(the catalog's gear + motor + the housing allowance; a drive moved to the base leaves its link),
a belt's mass at the joint it drives, the frozen bodies and the payload. A belt also adds its
pulleys' inertia to the joint (``I q̈`` in the torque, ``I`` in D_jj), its efficiency to the
transmission and its compliance in series with the gear's. The drives come from
:func:`ledlib.sizing.selection.select_pairs` — the lightest pair passing every check, of the gears
at least as stiff as the joint's level (``least``; 0: any) — fed back
until the choice repeats, as :func:`ledlib.sizing.arm.size_variants` does: a design whose loop
does not converge, or with a joint no pair can drive, or failing a structural check, is
infeasible. The moving mass is everything the arm carries (tubes, carried drives, belts, frozen
bodies; not the payload); the energy is the positive work the drives deliver per cycle through
their transmissions, summed over the joints and the duty cycles, J.
"""

from dataclasses import dataclass

import numpy as np

from ..sizing.arm import MAX_ROUNDS
from ..sizing.duty import time_weights
from ..sizing.seats import stiff_enough
from ..sizing.selection import joint_load, select_pairs
from .problem import G_M_S2
from .structural import (
    frequency_margin,
    lowest_natural_frequency_rad_s,
    lumped_compliance,
    stress_margins,
    tool_deflection_m,
)

#: Structural margins per design, beside each joint's tightest drive margin.
STRUCTURAL = ("yield", "shear", "wall", "deflection", "frequency", "reach")


@dataclass(frozen=True)
class Evaluation:
    """Designs (C,) evaluated: objective, feasibility, the drives (pair indices into each joint's
    pairs, −1: none) and their masses, kg, the tightest drive margin per joint, the structural margins
    (``yield``/``shear``/``wall`` (C, n) per link, ``deflection``, ``frequency``, ``reach`` (C,)),
    the tool deflection m and lowest natural frequency rad/s, the moving mass kg, and each joint's
    stiffness (C, n), N·m/rad (gear and belt in series; NaN: no pair)."""

    objective: np.ndarray
    feasible: np.ndarray
    converged: np.ndarray
    choice: np.ndarray
    drive_kg: np.ndarray
    drive_margin: np.ndarray
    margins: dict
    deflection_m: np.ndarray
    frequency_rad_s: np.ndarray
    moving_mass_kg: np.ndarray
    stiffness_Nm_per_rad: np.ndarray  # noqa: N815 (the unit's symbol)


def thetas(problem, geometry, options, drive_kg, base):
    """Body masses θ (C, K) in :func:`ledlib.sizing.structure.body_columns`' order, and the tube masses (C, n).

    ``options`` (C, n) option indices, ``drive_kg`` (C, n), ``base`` (C, n) drives on the base.
    """
    s, n = geometry.structure, problem.n
    tubes = np.stack([problem.tables[i].mass_per_m[options[:, i]] * s.lengths_m[i] for i in range(n)], axis=1)
    tips = np.zeros_like(tubes)
    for j, (seat, belt) in enumerate(zip(s.drives, problem.space.belts, strict=True)):
        if seat.on_link:
            carried = drive_kg[:, j] if belt is None else np.where(base[:, j], belt.mass_kg, drive_kg[:, j])
            tips[:, seat.on_link - 1] += carried
    tips[:, -1] += s.payload_kg
    fixed = np.tile([b.mass_kg for b in s.bodies], (len(tubes), 1))
    return np.concatenate([tubes, tips, fixed], axis=1), tubes


def belt_terms(problem, geometry, base):
    """Per cycle the belts' ``I q̈`` (C, N, n), N·m, and their inertias (C, n), kg·m²."""
    inertia = np.array([0.0 if b is None else b.inertia_kgm2 for b in problem.space.belts]) * base
    return [inertia[:, None, :] * c.qdd[None] for c in geometry.trajectories], inertia


def efficiencies(problem, base):
    """Transmission efficiency per design and joint (C, n): a belt's where the drive is on the base."""
    eta = np.array([1.0 if b is None else b.efficiency for b in problem.space.belts])
    return np.where(base, eta, 1.0)


def _loop(problem, geometry, options, base, placements, least, most):
    """The mass loop of :func:`ledlib.sizing.arm.size_variants` for C designs of one geometry, each joint's
    pairs those of its placement with gears at least ``least`` and at most ``most`` stiff (C, n), N·m/rad."""
    C, n, rules = len(options), problem.n, problem.rules
    drive = np.tile(geometry.structure.assumed_drive_kg(), (C, 1))
    eta = efficiencies(problem, base)
    extra, inertia = belt_terms(problem, geometry, base)
    choice, tight = np.full((C, n), -1), np.full((C, n), np.nan)
    history, done, converged = [], np.zeros(C, bool), np.zeros(C, bool)
    K = problem.stiffness_Nm_per_rad
    usable = [stiff_enough(K, least[:, j]) & ~(K[None, :] > most[:, j, None]) for j in range(n)]  # (C, P) per joint
    for _ in range(MAX_ROUNDS):
        rows = np.flatnonzero(~done)
        theta, _ = thetas(problem, geometry, options[rows], drive[rows], base[rows])
        torques = [Y.torques(theta) + e[rows] for Y, e in zip(geometry.columns, extra, strict=True)]
        inertias = [Y.inertias(theta) + inertia[rows, None, :] for Y in geometry.columns]
        new, margin = np.full((len(rows), n), -1), np.full((len(rows), n), np.nan)
        for j in range(n):
            for k, pairs in enumerate(problem.pairs[j]):  # designs of each placement with their pairs
                sel = np.flatnonzero(placements[rows, j] == k)
                if len(sel):
                    load = joint_load(j, geometry.trajectories, [T[sel] for T in torques], [D[sel] for D in inertias],
                                      float(eta[rows[sel[0]], j]))
                    new[sel, j], margin[sel, j] = select_pairs(load, pairs, rules, usable[j][rows[sel]])
        if history:
            same = np.all(new == choice[rows], axis=1)
            earlier = np.zeros(len(rows), bool)
            for old in history[:-1]:
                earlier |= np.all(new == old[rows], axis=1)
            converged[rows], done[rows] = same, same | earlier
        choice[rows], tight[rows] = new, margin
        history.append(choice.copy())
        mass = np.stack([problem.pairs[j][0].mass_kg[np.maximum(choice[:, j], 0)] for j in range(n)], axis=1)
        drive = np.where(done[:, None], drive, np.where(choice >= 0, mass + problem.housing_kg, drive))
        if done.all():
            break
    return choice, tight, drive, converged


def evaluate_designs(problem, designs, least=None, most=None):
    """Evaluate designs (C, 3n) exactly (see the module text); returns an :class:`Evaluation`.
    ``least`` (C, n): each joint's least gear stiffness, N·m/rad (default 0: any gear); ``most`` (C, n) its
    greatest (default inf: any).

    Examples
    --------
    The paper's arm as its file gives it (a space of one design):

    >>> from ledlib.sizing import load_structure
    >>> from ledlib.design.problem import design_problem
    >>> from ledlib.design.space import space_from_dict
    >>> s = load_structure()
    >>> e = evaluate_designs(design_problem(s, space_from_dict({}, s)), [[0] * 12])
    >>> bool(e.feasible[0]), round(float(e.moving_mass_kg[0]), 3), e.choice.shape
    (True, 12.431, (1, 4))
    """
    designs = np.atleast_2d(np.asarray(designs, dtype=int))
    options, lengths, placements = problem.split(designs)
    C, n = len(designs), problem.n
    base = problem.base(placements)
    least = np.zeros((C, n)) if least is None else np.broadcast_to(np.asarray(least, dtype=float), (C, n))
    most = np.full((C, n), np.inf) if most is None else np.broadcast_to(np.asarray(most, dtype=float), (C, n))
    out = {"choice": np.full((C, n), -1), "drive_margin": np.full((C, n), np.nan), "drive_kg": np.zeros((C, n)),
           "converged": np.zeros(C, bool), "deflection_m": np.full(C, np.nan), "frequency_rad_s": np.full(C, np.nan),
           "objective": np.full(C, np.inf), "moving_mass_kg": np.full(C, np.nan),
           "stiffness_Nm_per_rad": np.full((C, n), np.nan)}
    margins = {k: np.full((C, n), np.nan) for k in STRUCTURAL[:3]} | {k: np.full(C, np.nan) for k in STRUCTURAL[3:]}
    keys, groups = np.unique(lengths, axis=0, return_inverse=True)
    for g, key in enumerate(keys):
        rows = np.flatnonzero(groups.ravel() == g)
        geometry = problem.geometry[tuple(int(k) for k in key)]
        margins["reach"][rows] = geometry.reach_m
        if not geometry.trajectories:
            continue
        choice, tight, drive, converged = _loop(problem, geometry, options[rows], base[rows], placements[rows],
                                                least[rows], most[rows])
        out["choice"][rows], out["drive_margin"][rows], out["drive_kg"][rows] = choice, tight, drive
        out["converged"][rows] = converged
        theta, tubes = thetas(problem, geometry, options[rows], drive, base[rows])
        _structural(problem, geometry, options[rows], theta, tubes, choice, placements[rows], base[rows], rows, out,
                    margins)
        carried = np.array([seat.on_link > 0 for seat in geometry.structure.drives]) & ~base[rows]
        belts = np.array([0.0 if b is None else b.mass_kg for b in problem.space.belts]) * base[rows]
        moving = tubes.sum(1) + (drive * carried).sum(1) + belts.sum(1) + sum(b.mass_kg for b in
                                                                               geometry.structure.bodies)
        out["moving_mass_kg"][rows] = moving
        out["objective"][rows] = moving if problem.objective == "mass" else _energy(problem, geometry, theta,
                                                                                      base[rows])
    drives_ok = (out["choice"] >= 0).all(axis=1) & out["converged"]
    structural_ok = np.ones(C, bool)
    for value in margins.values():
        fails = value < 0  # NaN (unknown, e.g. no local-buckling limit for a material) does not fail
        structural_ok &= ~(fails.any(axis=1) if fails.ndim == 2 else fails)
    feasible = drives_ok & structural_ok
    out["objective"] = np.where(feasible, out["objective"], np.inf)
    return Evaluation(feasible=feasible, margins=margins, **out)


def _energy(problem, geometry, theta, base):
    """Positive work the drives deliver per cycle through their transmissions, J (C,)."""
    extra, _ = belt_terms(problem, geometry, base)
    eta = efficiencies(problem, base)
    total = 0.0
    for Y, e, cycle in zip(geometry.columns, extra, geometry.trajectories, strict=True):
        power = (Y.torques(theta) + e) * cycle.qd[None]
        total = total + np.einsum("cnj,n->c", np.maximum(power, 0.0) / eta[:, None, :], time_weights(cycle.t_s))
    return total


def _structural(problem, geometry, options, theta, tubes, choice, placements, base, rows, out, margins):
    n = problem.n
    peaks = np.max([M.peaks(theta) for M in geometry.moments], axis=0)  # (C, n, 3)
    for i, table in enumerate(problem.tables):
        k = options[:, i]
        props = type(table.props)(**{f: getattr(table.props, f)[k] for f in table.props.__dataclass_fields__})
        m = stress_margins(props, peaks[:, i, 0], peaks[:, i, 1], peaks[:, i, 2], table.yield_Pa[k], table.shear_Pa[k],
                           problem.rules.torque_safety)
        margins["yield"][rows, i], margins["shear"][rows, i] = m["yield_margin"], m["shear_margin"]
        margins["wall"][rows, i] = table.wall_margin[k]
    stiffness = np.full(choice.shape, np.nan)
    for j in range(n):
        for k, pairs in enumerate(problem.pairs[j]):
            at = (placements[:, j] == k) & (choice[:, j] >= 0)
            stiffness[at, j] = pairs.drive["stiffness_Nm_per_rad"][choice[at, j]]
    out["stiffness_Nm_per_rad"][rows] = stiffness
    deflection, frequency = arm_stiffness(problem, geometry, options, theta, tubes, stiffness)
    out["deflection_m"][rows], out["frequency_rad_s"][rows] = deflection, frequency
    margins["deflection"][rows] = problem.max_deflection_m / deflection - 1
    margins["frequency"][rows] = frequency_margin(frequency, problem.frequency_rad_s, 1.0)


def pitch_chain(problem, geometry, options, theta, tubes):
    """The pitch chain (links 2..n) of C designs: lengths m, E I N·m², tube masses kg, and the point
    masses at the links' distal ends kg (the frozen bodies lumped there: conservative), (C, n − 1) each."""
    s, n = geometry.structure, problem.n
    L = np.tile(s.lengths_m[1:], (len(tubes), 1))
    EI = np.stack([problem.tables[i].bending_stiffness_Nm2[options[:, i]] for i in range(1, n)], axis=1)
    tips = theta[:, n + 1:2 * n].copy()
    for b, mass in zip(s.bodies, theta[:, 2 * n:].T, strict=True):
        if b.link > 1:
            tips[:, b.link - 2] += mass
    return L, EI, tubes[:, 1:], tips


def arm_stiffness(problem, geometry, options, theta, tubes, stiffness):
    """The tool's deflection, m, and the lowest natural frequency, rad/s (C,), of the pitch chain
    (links 2..n stretched out), with joint stiffnesses (C, n) N·m/rad (gear and belt in series)."""
    L, EI, tubes, tips = pitch_chain(problem, geometry, options, theta, tubes)
    known = np.isfinite(stiffness[:, 1:]).all(axis=1)  # else no pair (infeasible) or an unknown stiffness: NaN
    deflection, frequency = np.full(len(tubes), np.nan), np.full(len(tubes), np.nan)
    L, EI, tubes, tips, K = L[known], EI[known], tubes[known], tips[known], stiffness[known, 1:]
    deflection[known] = tool_deflection_m(L, EI, G_M_S2 * tubes, G_M_S2 * tips, 1 / K)
    frequency[known] = lowest_natural_frequency_rad_s(L, tubes, tips, lumped_compliance(L, EI, K))
    return deflection, frequency
