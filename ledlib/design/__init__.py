"""The lightest arm for a task (issue 23): the design space, the structural checks, and the
bounded search (wired to the sizing's drive checks and these structural ones in a later step).

The layer sits above :mod:`ledlib.sizing` (it evaluates designs through the sizing's own model
and checks, never a copy of them) and below the figures and panels. Cut by job:

=========================  =========================================================================
:mod:`.tables`             the standard tube sizes (``data/sections.csv``) and the materials'
                           strength figures (``data/material_strength.csv``), each row citing its source
:mod:`.space`              the design space: per link material, section and length choices, per
                           joint drive placements (a belt with its efficiency, mass, inertia and
                           compliance); read from a ``[design]`` table, validated, counted
:mod:`.loads`              the moments each link's root section carries over a cycle (bending in
                           two planes, torsion), linear in the body masses: many designs at once
:mod:`.structural`         tube section properties; per-link stress (von Mises and shear against
                           strength / safety factor), the tool's static deflection, the lowest
                           natural frequency of a lumped model, reach: each with its margin,
                           vectorised over candidates
:mod:`.search`             branch and bound over boxes of a discrete space, given a bound that is
                           exact on single designs; an executor passed in; the gap and the counts
:mod:`.cluster`            where a search's batches are bounded: this process, a Dask
                           ``LocalCluster``, a running cluster; its tqdm bar
:mod:`.front`              the exact Pareto front of two objectives by one branch and bound that
                           keeps the non-dominated designs met
:mod:`.nsga`               the comparison: pymoo's NSGA-II on the same integer problem
=========================  =========================================================================
"""
