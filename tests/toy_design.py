"""A toy design problem with the arm's monotone structure, for the search's generic parts.

V parts, each in k sizes: a larger size is heavier (mass), stronger and stiffer (compliance
falls); a design is feasible when its parts' strengths sum to at least a threshold (a
knapsack-like mass minimisation). Whole-number masses and compliances make ties, which the
front's tie-break must handle. The bounds are module-level functions bound with
``functools.partial`` so that Dask workers receive them by pickling; every design's true values
come from :func:`every_design`'s plain enumeration, independent of the bounding.
"""

import itertools
from dataclasses import dataclass
from functools import partial

import numpy as np


@dataclass(frozen=True)
class Toy:
    """Per part and size (V, k): ``mass`` (kg), ``strength``, ``compliance``; the ``threshold``."""

    mass: np.ndarray
    strength: np.ndarray
    compliance: np.ndarray
    threshold: float

    @property
    def sizes(self):
        return list(self.mass.shape[1:]) * self.mass.shape[0]

    def mass_bound(self):
        """``bound(lo, hi) -> (least mass, certainly infeasible)`` for the search."""
        return partial(mass_bound, self.mass, self.strength, self.threshold)

    def two_bounds(self):
        """``bounds(lo, hi) -> (least mass, least compliance, certainly infeasible)`` for the front."""
        return partial(two_bounds, self.mass, self.strength, self.compliance, self.threshold)


def toy(seed, parts=4, k=5, share=0.6):
    """A random toy problem; ``share`` of the strongest design's strength is required."""
    rng = np.random.default_rng(seed)
    mass = np.cumsum(rng.integers(1, 4, (parts, k)), axis=1).astype(float)
    strength = np.cumsum(rng.uniform(0.5, 2.0, (parts, k)), axis=1)
    compliance = np.cumsum(rng.integers(1, 4, (parts, k)), axis=1)[:, ::-1].astype(float)
    return Toy(mass, strength, compliance, share * strength[:, -1].sum())


def mass_bound(mass, strength, threshold, lo, hi):
    rows = np.arange(mass.shape[0])
    return mass[rows, lo].sum(axis=1), strength[rows, hi].sum(axis=1) < threshold


def two_bounds(mass, strength, compliance, threshold, lo, hi):
    rows = np.arange(mass.shape[0])
    least_mass, infeasible = mass_bound(mass, strength, threshold, lo, hi)
    return least_mass, compliance[rows, hi].sum(axis=1), infeasible


def every_design(problem):
    """Every design (N, V) with its mass, compliance and feasibility, by enumeration and plain sums."""
    parts, k = problem.mass.shape
    designs = np.array(list(itertools.product(range(k), repeat=parts)))
    picked = [[(problem.mass[v, i], problem.strength[v, i], problem.compliance[v, i]) for v, i in enumerate(d)]
              for d in designs]
    mass = np.array([sum(p[0] for p in row) for row in picked])
    strength = np.array([sum(p[1] for p in row) for row in picked])
    compliance = np.array([sum(p[2] for p in row) for row in picked])
    return designs, mass, compliance, strength >= problem.threshold
