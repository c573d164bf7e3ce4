"""Actuator sizing (the paper's section 6: the dynamic analysis "can be directly used by an
industrial engineer to select suitable actuators"): what each joint's duty cycle asks of its
drive, which motor + gear pair of a real catalog does it, and how the design changes that.

The layer is cut by job:

=========================  =========================================================================
:mod:`.catalog`            the actuator catalog (``data/actuators/*.csv``) and the materials table,
                           validated (empty cell = unknown figure)
:mod:`.records`            gear and motor records in SI, one type for every catalog format
:mod:`.mgdb`               the MGDB reader (``data/actuators/mgdb``: maxon, Faulhaber, Allied Motion)
:mod:`.catalogs`           catalog folders of either format (told apart by their columns) as one set
                           of records: ``data/actuators`` is today's tables and MGDB's
:mod:`.motor_model`        the motor as an electrical and thermal machine: current, voltage, speed–torque
                           line, winding temperature, continuous torque along the speed
:mod:`.envelope`           a motor's torque–speed envelope (rating, thermal model, voltage line, peak)
:mod:`.drive_limits`       per drive: the current limit that protects the gear, the joint's lowest natural
                           frequency against the control bandwidth, braking energy on the DC bus
:mod:`.structure`          structure apart from drives: sections × material, drives as bodies where
                           they sit; :mod:`.structure_file` reads it from a robot file's ``[sizing]``
:mod:`.trajectory`         duty cycles: the paper's cases or a CSV ``t_s, q1..qn``
:mod:`.task_sizing`        any arm (a URDF) against a task file: its duty cycle, the payload at the tool
                           point, the model's own effort and velocity limits checked against it
:mod:`.model`              joint loads of many variants at once (linear in the body masses)
:mod:`.duty`               joint requirements: peak, RMS, cube-mean torque, speeds, power, energy
:mod:`.checks`             the checks of a pair (gear torques, speeds, life; motor RMS, peak, speed;
                           inertia ratio), vectorised over catalog pairs
:mod:`.selection`          the lightest feasible pair per joint
:mod:`.infeasible`         where none is: the binding check, the best candidate of a class that could
                           do the job, what it lacks and what would fix it
:mod:`.arm`                the loop that feeds the selected drives' masses back until stable
:mod:`.studies`            design studies: material, length, payload, drives relocated to the base
:mod:`.report`             tables, the CSV and the self-contained HTML report
:mod:`.command`            ``python -m ledlib size``
:mod:`.bench`              the sizing row of ``python -m ledlib bench``
=========================  =========================================================================

>>> from ledlib.sizing import load_catalog, load_structure, case_trajectories, size_arm
>>> s = load_structure()
>>> result = size_arm(s, case_trajectories(s.robot), load_catalog())
>>> result.converged, result.feasible
(True, True)
"""

import importlib

#: Public name -> the module that defines it. Imported on first use (PEP 562), so that
#: ``python -m ledlib`` can build its parser from :mod:`.command` without loading pandas.
_EXPORTS = {
    "SizingResult": "arm", "case_trajectories": "arm", "size_arm": "arm", "size_variants": "arm",
    "selectable_pairs": "arm",
    "Catalog": "catalog", "Material": "catalog", "load_catalog": "catalog", "load_materials": "catalog",
    "material": "catalog", "CHECKS": "checks", "Rules": "checks", "pair_table": "checks",
    "JointRequirements": "duty", "cube_mean_torque": "duty", "joint_requirements": "duty",
    "Structure": "structure", "load_structure": "structure_file", "structure_from_dict": "structure_file",
    "Trajectory": "trajectory", "joint_rates": "trajectory",
    "read_trajectory_csv": "trajectory", "trajectory_from_case": "trajectory",
    "design_sweep": "studies", "length_study": "studies", "material_study": "studies", "payload_study": "studies",
    "relocation_study": "studies",
}
__all__ = sorted(_EXPORTS)


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(list(globals()) + __all__)
