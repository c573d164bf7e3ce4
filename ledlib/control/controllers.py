"""The control strategies: one call shape, five strategies, gains with units.

Every controller is a frozen dataclass that turns the measured state and the reference into
a commanded **joint** torque, ``joint_torque(q, qd, ref, terms) -> (S, n)`` N·m, and a motor
torque ``controller(q, qd, ref, terms) = joint_torque / (N η)`` (the drive's current limit is
the plant's business: :mod:`ledlib.control.simulate` saturates τ_m). ``terms`` holds D(q),
h(q, q̇), C(q) of the controller's own ``model`` at the measured state (computed once per step
for every controller sharing a model); ``ref`` the reference q_r, q̇_r, q̈_r and anything the
controller precomputed along it (:meth:`feedforward`). With e = q_r − q:

=========================  =========================================================================
``pd``                     ``K_p e + K_d ė`` — independent joints, no model
``pd-gravity``             ``K_p e + K_d ė + Ĉ(q)`` — gravity compensated at the measured pose
``gravity-feedforward``    ``K_p e + K_d ė + Ĉ(q_r)`` — D and h neglected, gravity fed forward
``computed-torque-         ``M̂ (q̈_r + K_d ė + K_p e) + ĥ + Ĉ + F̂(q̇)``, ``M̂ = diag(D̂) + N²J_m``:
diagonal``                 the off-diagonal D_ij set to zero
``computed-torque``        the same with the full ``M̂ = D̂ + N²J_m``
=========================  =========================================================================

``ComputedTorque(inertia="drives")`` (not one of the five; notebook 07 uses it) is the same law
with the arm's D and h neglected altogether, ``M̂ = N²J_m``: the three model levels of the
paper's question with the same feedback, feed-forward of gravity, drive inertia and friction.

Hats are the controller's model (which may differ from the plant: parameter mismatch); F̂ is
the drives' friction, fed forward on the measured rate. PD gains are joint-side,
``kp_Nm_per_rad``, ``kd_Nms_per_rad``; computed-torque gains are a natural frequency
``omega_rad_s`` and damping ratio ``zeta`` of the error dynamics ``ë + 2ζω ė + ω² e = 0``.
:func:`pd_gains` gives PD gains with the same ω at the heaviest pose, so strategies compare at
equal bandwidth.
"""

import functools
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ..errors import LedlibError
from ..validate import real_array
from .drives import Drives

#: The strategies by the names the command line and the notebook use.
STRATEGIES = ("pd", "pd-gravity", "gravity-feedforward", "computed-torque-diagonal", "computed-torque")
#: The five and computed torque with the arm's D and h neglected (``ComputedTorque(inertia="drives")``).
ALL_STRATEGIES = (*STRATEGIES, "computed-torque-drives-only")
#: Default closed-loop natural frequency, rad/s, and damping ratio.
DEFAULT_OMEGA_RAD_S = 20.0
DEFAULT_ZETA = 1.0
#: The largest gain (of any unit) a controller takes: squared, or times an arm's inertia, it stays a float.
MAX_GAIN = 1e100


class Controller(Protocol):
    """What the simulation calls: see the module docstring."""

    drives: Drives
    model: object
    needs: tuple

    def feedforward(self, model, q_ref, qd_ref, qdd_ref): ...

    def joint_torque(self, q, qd, ref, terms): ...


def _gains(values, n, name, where):
    gains = np.broadcast_to(real_array(values, name, where), (n,)) if np.ndim(values) == 0 else \
        real_array(values, name, where)
    if gains.shape != (n,):
        raise LedlibError(f"{where}: {name} has shape {gains.shape}: give one number or one per joint ({n})")
    for bad, rule in ((~(gains > 0), "> 0"), (gains > MAX_GAIN, f"<= {MAX_GAIN:g}")):
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise LedlibError(f"{where}: {name} of joint {j + 1} is {gains[j]:g}: gains must be {rule}")
    out = np.array(gains, dtype=float)
    out.flags.writeable = False
    return out


class _Base:
    """Shared parts: the motor torque from the joint torque, a label, no feed-forward."""

    needs = ()

    def __call__(self, q, qd, ref, terms):
        return self.joint_torque(q, qd, ref, terms) / self.drives.torque_gain

    def feedforward(self, model, q_ref, qd_ref, qdd_ref):
        """Nothing precomputed along the reference (None)."""
        return None

    def _check(self, where):
        if not isinstance(self.drives, Drives):
            raise LedlibError(f"{where}: drives must be a ledlib.control.Drives, got {type(self.drives).__name__}")
        if self.needs and self.model is None:
            raise LedlibError(f"{where}: needs a model (a Manipulator) for its feed-forward")
        if self.model is not None:
            self.drives.check_joints(self.model.n, where)


@dataclass(frozen=True, eq=False)
class PD(_Base):
    """Independent-joint PD: ``T = K_p e + K_d ė`` at the joint.

    Parameters
    ----------
    drives : Drives
    kp_Nm_per_rad, kd_Nms_per_rad : float or array_like (n,)
        Joint-side gains, N·m/rad and N·m·s/rad, > 0.

    Examples
    --------
    >>> from ledlib.control import load_drives
    >>> pd = PD(load_drives(), kp_Nm_per_rad=1000.0, kd_Nms_per_rad=100.0)
    >>> pd.kp_Nm_per_rad.tolist(), pd.name
    ([1000.0, 1000.0, 1000.0, 1000.0], 'pd')
    >>> PD(load_drives(), kp_Nm_per_rad=[1000, 1000, 0, 1000], kd_Nms_per_rad=100.0)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: PD: kp_Nm_per_rad of joint 3 is 0: gains must be > 0
    """

    drives: Drives
    kp_Nm_per_rad: np.ndarray  # noqa: N815 (the unit's symbol)
    kd_Nms_per_rad: np.ndarray  # noqa: N815 (the unit's symbol)
    model: object = None
    name = "pd"

    def __post_init__(self):
        where = type(self).__name__
        if not isinstance(self.drives, Drives):
            raise LedlibError(f"{where}: drives must be a ledlib.control.Drives, got {type(self.drives).__name__}")
        object.__setattr__(self, "kp_Nm_per_rad", _gains(self.kp_Nm_per_rad, self.drives.n, "kp_Nm_per_rad", where))
        object.__setattr__(self, "kd_Nms_per_rad", _gains(self.kd_Nms_per_rad, self.drives.n, "kd_Nms_per_rad",
                                                          where))
        self._check(where)

    def feedback(self, q, qd, ref):
        """``K_p e + K_d ė``, (S, n) N·m, e = q_r − q.

        >>> from types import SimpleNamespace
        >>> from ledlib.control import load_drives
        >>> ref = SimpleNamespace(q=np.full((1, 4), 0.01), qd=np.zeros((1, 4)))
        >>> PD(load_drives(), 1000.0, 100.0).joint_torque(np.zeros((1, 4)), np.zeros((1, 4)), ref, None).tolist()
        [[10.0, 10.0, 10.0, 10.0]]
        """
        return self.kp_Nm_per_rad * (ref.q - q) + self.kd_Nms_per_rad * (ref.qd - qd)

    def joint_torque(self, q, qd, ref, terms):
        """Commanded joint torque, (S, n) N·m."""
        return self.feedback(q, qd, ref)


@dataclass(frozen=True, eq=False)
class PDGravity(PD):
    """PD plus gravity compensation at the measured pose: ``T = K_p e + K_d ė + Ĉ(q)``.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> PDGravity(load_drives(), 1000.0, 100.0, model=paper_arm()).needs
    ('C',)
    """

    name = "pd-gravity"
    needs = ("C",)

    def joint_torque(self, q, qd, ref, terms):
        """Commanded joint torque, (S, n) N·m."""
        return self.feedback(q, qd, ref) + terms.C


@dataclass(frozen=True, eq=False)
class GravityFeedforward(PD):
    """PD plus the model's gravity along the reference: ``T = K_p e + K_d ė + Ĉ(q_r)`` (D, h neglected).

    Ĉ(q_r) depends on the reference only, so it is computed once for the whole run.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> ff = GravityFeedforward(load_drives(), 1000.0, 100.0, model=paper_arm())
    >>> q = np.array([[0.0, 0.3, -0.5, 0.2]])
    >>> bool(np.allclose(ff.feedforward(paper_arm(), q, 0 * q, 0 * q), paper_arm().gravity_terms(q)))
    True
    """

    name = "gravity-feedforward"

    def __post_init__(self):
        super().__post_init__()
        if self.model is None:
            raise LedlibError("GravityFeedforward: needs a model (a Manipulator) for its feed-forward")

    def feedforward(self, model, q_ref, qd_ref, qdd_ref):
        """Ĉ(q_r) at every reference sample, (M, n) N·m, for q_r (M, n)."""
        return model.gravity_terms(q_ref)

    def joint_torque(self, q, qd, ref, terms):
        """Commanded joint torque, (S, n) N·m."""
        return self.feedback(q, qd, ref) + ref.feedforward


@dataclass(frozen=True, eq=False)
class ComputedTorque(_Base):
    """Computed torque: ``T = M̂(q) (q̈_r + 2ζω ė + ω² e) + ĥ + Ĉ + F̂(q̇)``.

    Parameters
    ----------
    drives : Drives
        Known to the controller (their N²J_m in M̂, their friction F̂ fed forward).
    model : Manipulator
        The dynamics it believes in (the plant, or a mismatched copy).
    omega_rad_s : float or array_like (n,)
        Natural frequency of the error dynamics, rad/s, > 0.
    zeta : float or array_like (n,)
        Damping ratio, > 0.
    inertia : {"full", "diagonal", "drives"}
        M̂ = D̂ + N²J_m; diag(D̂) + N²J_m (the off-diagonal D_ij set to zero); or N²J_m alone
        (the arm's D, and its h, neglected: only Ĉ and the drives are modelled).
    compensate_friction : bool
        Feed the drives' friction forward on the measured rate.

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> ct = ComputedTorque(load_drives(), paper_arm(), omega_rad_s=20.0, inertia="diagonal")
    >>> ct.name, ct.needs
    ('computed-torque-diagonal', ('D', 'h', 'C'))
    >>> ComputedTorque(load_drives(), paper_arm(), omega_rad_s=-5.0)
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: ComputedTorque: omega_rad_s of joint 1 is -5: gains must be > 0
    """

    drives: Drives
    model: object
    omega_rad_s: np.ndarray = DEFAULT_OMEGA_RAD_S
    zeta: np.ndarray = DEFAULT_ZETA
    inertia: str = "full"
    compensate_friction: bool = True
    name: str = field(init=False)

    @property
    def needs(self):
        """The model terms it uses at the measured state."""
        return ("C",) if self.inertia == "drives" else ("D", "h", "C")

    def __post_init__(self):
        where = "ComputedTorque"
        if self.inertia not in ("full", "diagonal", "drives"):
            raise LedlibError(f"{where}: inertia {self.inertia!r} is not 'full', 'diagonal' or 'drives'")
        if not isinstance(self.drives, Drives):
            raise LedlibError(f"{where}: drives must be a ledlib.control.Drives, got {type(self.drives).__name__}")
        object.__setattr__(self, "omega_rad_s", _gains(self.omega_rad_s, self.drives.n, "omega_rad_s", where))
        object.__setattr__(self, "zeta", _gains(self.zeta, self.drives.n, "zeta", where))
        object.__setattr__(self, "name", "computed-torque" + {"full": "", "diagonal": "-diagonal",
                                                              "drives": "-drives-only"}[self.inertia])
        self._check(where)

    @functools.cached_property   # frozen: computed once, read at every step of a simulation
    def kp_per_s2(self):
        """ω², (n,), 1/s²."""
        return self.omega_rad_s**2

    @functools.cached_property
    def kd_per_s(self):
        """2ζω, (n,), 1/s."""
        return 2 * self.zeta * self.omega_rad_s

    def joint_torque(self, q, qd, ref, terms):
        """Commanded joint torque, (S, n) N·m, from the model's ``terms`` (D, h, C) at the measured state.

        >>> from types import SimpleNamespace
        >>> from ledlib import paper_arm
        >>> from ledlib.control import load_drives
        >>> ct, q = ComputedTorque(load_drives(), paper_arm()), np.zeros((1, 4))
        >>> terms = SimpleNamespace(D=paper_arm().inertia_matrix(q), h=q, C=paper_arm().gravity_terms(q))
        >>> ct.joint_torque(q, q, SimpleNamespace(q=q, qd=q, qdd=q), terms).round(2).tolist()  # holds the pose
        [[0.0, 38.87, 11.4, 1.1]]
        """
        v = ref.qdd + self.kd_per_s * (ref.qd - qd) + self.kp_per_s2 * (ref.q - q)
        torque = self.drives.reflected_inertia_kg_m2 * v + terms.C
        if self.inertia == "full":
            torque = torque + np.einsum("sij,sj->si", terms.D, v) + terms.h
        elif self.inertia == "diagonal":
            torque = torque + np.einsum("sii->si", terms.D) * v + terms.h
        if self.compensate_friction:
            torque = torque + self.drives.friction(qd)
        return torque


@dataclass(frozen=True, eq=False)
class ZeroTorque(_Base):
    """No control at all: τ_m = 0 (the arm moves as gravity and its initial rates make it).

    Examples
    --------
    >>> from ledlib.control import load_drives
    >>> ZeroTorque(load_drives()).joint_torque(np.ones((2, 4)), np.ones((2, 4)), None, None).tolist()[0]
    [0.0, 0.0, 0.0, 0.0]
    """

    drives: Drives
    model: object = None
    name = "zero-torque"

    def __post_init__(self):
        self._check("ZeroTorque")

    def joint_torque(self, q, qd, ref, terms):
        """Zeros, (S, n) N·m."""
        return np.zeros_like(q)


def pd_gains(robot, drives, q, omega_rad_s=DEFAULT_OMEGA_RAD_S, zeta=DEFAULT_ZETA):
    """Joint-side PD gains with natural frequency ω at the heaviest of the given poses.

    ``K_p = M ω²``, ``K_d = 2 ζ ω M`` with ``M_j = max_q D_jj(q) + N_j² J_mj``: the effective
    inertia of joint j alone. So a PD strategy and computed torque with the same ω compare at
    equal bandwidth (the PD is faster where the arm is lighter).

    Parameters
    ----------
    robot : Manipulator
    drives : Drives
    q : array_like, (N, n)
        Poses, rad (e.g. the reference's).
    omega_rad_s, zeta : float or array_like (n,)
        rad/s, and dimensionless.

    Returns
    -------
    kp_Nm_per_rad, kd_Nms_per_rad : numpy.ndarray, (n,)

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> kp, kd = pd_gains(paper_arm(), load_drives(), np.zeros((1, 4)), omega_rad_s=10.0)
    >>> kp.round(1).tolist(), kd.round(2).tolist()
    ([264.7, 327.1, 61.6, 18.5], [52.94, 65.41, 12.32, 3.7])
    """
    where = "pd_gains"
    drives.check_joints(robot.n, where)
    omega = _gains(omega_rad_s, robot.n, "omega_rad_s", where)
    damping = _gains(zeta, robot.n, "zeta", where)
    D = robot.inertia_matrix(np.atleast_2d(q))
    M = np.einsum("nii->ni", D).max(axis=0) + drives.reflected_inertia_kg_m2
    return M * omega**2, 2 * damping * omega * M


def make_controller(strategy, robot, drives, model=None, omega_rad_s=DEFAULT_OMEGA_RAD_S, zeta=DEFAULT_ZETA,
                    poses=None):
    """A controller by strategy name, all at the same closed-loop bandwidth ω.

    Parameters
    ----------
    strategy : str
        One of :data:`ALL_STRATEGIES`.
    robot : Manipulator
        The plant (for the PD gains' effective inertia).
    drives : Drives
    model : Manipulator, optional
        The controller's model; the plant itself by default.
    omega_rad_s, zeta : float
        rad/s, and dimensionless.
    poses : array_like (N, n), optional
        Where the PD gains take the heaviest inertia (:func:`pd_gains`); robot's zero pose by
        default.

    Returns
    -------
    Controller

    Examples
    --------
    >>> from ledlib import paper_arm
    >>> from ledlib.control import load_drives
    >>> [make_controller(s, paper_arm(), load_drives()).name for s in ALL_STRATEGIES] == list(ALL_STRATEGIES)
    True
    >>> make_controller("lqr", paper_arm(), load_drives())
    Traceback (most recent call last):
    ...
    ledlib.errors.LedlibError: unknown strategy 'lqr': choose from pd, pd-gravity, gravity-feedforward, \
computed-torque-diagonal, computed-torque, computed-torque-drives-only
    """
    if strategy not in ALL_STRATEGIES:
        raise LedlibError(f"unknown strategy {strategy!r}: choose from {', '.join(ALL_STRATEGIES)}")
    model = robot if model is None else model
    if strategy.startswith("computed-torque"):
        inertia = {"computed-torque": "full", "computed-torque-diagonal": "diagonal",
                   "computed-torque-drives-only": "drives"}[strategy]
        return ComputedTorque(drives, model, omega_rad_s, zeta, inertia)
    kp, kd = pd_gains(robot, drives, np.zeros((1, robot.n)) if poses is None else poses, omega_rad_s, zeta)
    kind = {"pd": PD, "pd-gravity": PDGravity, "gravity-feedforward": GravityFeedforward}[strategy]
    return kind(drives, kp, kd) if kind is PD else kind(drives, kp, kd, model=model)
