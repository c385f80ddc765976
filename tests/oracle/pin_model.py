"""A Pinocchio model built from a symdyn spec, and its dynamics at one state.

Construction (one joint per link, ``JointModelRZ`` for revolute, ``JointModelPZ`` for
prismatic). Each DH link transform is split as ``A_i = P_i · J(q_i) · S_i`` with the joint
motion J about/along the local z axis:

* standard (distal): ``A_i = Rz(θ_i) Tz(d_i) · J(q_i) · Tx(a_i) Rx(α_i)``; the joint frame of
  joint i is DH frame i−1 moved by the constant ``P_i = Rz(θ_i) Tz(d_i)`` (both commute
  with a rotation about / translation along z, so the offsets may sit before the joint);
  the body (DH frame i) sits at ``S_i = Tx(a_i) Rx(α_i)`` in the joint frame;
* modified (proximal): ``A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) · J(q_i)``, ``S_i = I``;
* joint placements (``convention: urdf``): ``P_i`` is the product of the link's origins
  ``[Rz(yaw) Ry(pitch) Rx(roll) | xyz]`` (URDF semantics), the joint turns about / slides
  along the spec's unit axis (``JointModelRevoluteUnaligned`` / ``PrismaticUnaligned``), and
  the body sits in the joint frame, ``S_i = I``.

So joint i is placed at ``S_{i−1} · P_i`` in joint i−1's frame (``S_0 = I``: the base),
and link i's spatial inertia (mass, COM and COM inertia given in DH frame i) is
appended to joint i through ``S_i``. The spec's payload is one more body appended to joint
n at the tool frame, ``S_n · tool`` (com and inertia given in tool axes). ``model.armature = G²·Jm``; rnea and crba add it
(rnea adds ``armature ⊙ qdd``, crba puts it on M's diagonal). Friction is not modelled
by Pinocchio's algorithms: add symdyn's ``F`` yourself if the spec has friction.
``model.gravity.linear`` is the spec's gravity unchanged: Pinocchio's gravity is the
gravitational acceleration (default ``[0, 0, −9.81]``), like the spec's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import sympy as sp

from symdyn.robot.spec import RobotSpec

__all__ = ["pin_model", "pin_dynamics", "PinResult", "pin_kinematic_model", "pin_kinematics",
           "PinKinematics"]


def _f(value) -> float:
    expr = sp.sympify(value)
    if expr.free_symbols:
        raise ValueError(f"value {expr} has free symbols {sorted(map(str, expr.free_symbols))}; "
                         "substitute numbers first (RobotSpec.substitute)")
    return float(expr)


def _rx(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _rz(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0], [0, 0, 1]])


def _ry(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, 0.0, s], [0, 1, 0], [-s, 0, c]])


def _placement(origin) -> pin.SE3:
    """The URDF origins ``((xyz, rpy), ...)`` of a link, applied left to right."""
    placement = pin.SE3.Identity()
    for xyz, (roll, pitch, yaw) in origin:
        rotation = _rz(_f(yaw)) @ _ry(_f(pitch)) @ _rx(_f(roll))
        placement = placement * _se3(rotation, [_f(x) for x in xyz])
    return placement


def _se3(rotation: np.ndarray, translation) -> pin.SE3:
    return pin.SE3(np.asarray(rotation, float), np.asarray(translation, float))


def pin_model(spec: RobotSpec) -> tuple[pin.Model, pin.Data]:
    """Pinocchio ``(Model, Data)`` of the spec; joint k of the spec is Pinocchio joint k.

    Examples
    --------
    >>> from symdyn.robot.reader import load_spec_text
    >>> model, data = pin_model(load_spec_text('''
    ... name: one
    ... convention: modified
    ... links:
    ...   - {joint: prismatic, a: 1, alpha: pi/2, d: 0, theta: 0, mass: 2, com: [0, 0, 0],
    ...      inertia: [0, 0, 0, 0, 0, 0]}
    ... '''))
    >>> model.nq, float(pin.crba(model, data, np.zeros(1))[0, 0])
    (1, 2.0)
    """
    model = pin.Model()
    model.name = spec.name
    modified = spec.convention == "modified"
    parent = 0
    after_previous = pin.SE3.Identity()      # S_{i-1}
    armature = []
    for k, link in enumerate(spec.links, start=1):
        a, alpha, d, theta = (_f(x) for x in (link.a, link.alpha, link.d, link.theta))
        if spec.convention == "urdf":
            before, after = _placement(link.origin or ()), pin.SE3.Identity()
            axis = np.array([_f(x) for x in link.axis])
            joint_model = pin.JointModelRevoluteUnaligned(axis) if link.is_revolute \
                else pin.JointModelPrismaticUnaligned(axis)
        elif modified:
            before = _se3(_rx(alpha), [a, 0, 0]) * _se3(_rz(theta), [0, 0, d])
            after = pin.SE3.Identity()
        else:
            before = _se3(_rz(theta), [0, 0, d])
            after = _se3(_rx(alpha), [a, 0, 0])
        if spec.convention != "urdf":
            joint_model = pin.JointModelRZ() if link.is_revolute else pin.JointModelPZ()
        joint = model.addJoint(parent, joint_model, after_previous * before, f"joint{k}")
        com = np.array([_f(c) for c in link.com])
        ixx, iyy, izz, ixy, iyz, ixz = (_f(x) for x in link.inertia)
        inertia_com = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        body = pin.Inertia(_f(link.mass), com, inertia_com)   # in DH frame i
        model.appendBodyToJoint(joint, after.act(body), pin.SE3.Identity())
        armature.append(_f(link.motor.gear) ** 2 * _f(link.motor.inertia)
                        if link.motor is not None else 0.0)
        parent, after_previous = joint, after
    if spec.payload is not None:
        # the payload: one more body on the last joint, at the tool frame (S_n · tool)
        payload = spec.payload
        ixx, iyy, izz, ixy, iyz, ixz = (_f(x) for x in payload.inertia)
        body = pin.Inertia(_f(payload.mass), np.array([_f(c) for c in payload.com]),
                           np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]))
        tool = after_previous * _placement(spec.tool)
        model.appendBodyToJoint(parent, tool.act(body), pin.SE3.Identity())
    model.armature = np.array(armature)
    model.gravity = pin.Motion(np.array([_f(g) for g in spec.gravity]), np.zeros(3))
    return model, model.createData()


def _afters(spec: RobotSpec) -> list:
    """``S_i`` per link: link frame i in joint frame i (see the module notes)."""
    result = []
    for link in spec.links:
        if spec.convention == "standard":
            result.append(_se3(_rx(_f(link.alpha)), [_f(link.a), 0, 0]))
        else:
            result.append(pin.SE3.Identity())
    return result


def pin_kinematic_model(spec: RobotSpec) -> tuple[pin.Model, pin.Data, list[int]]:
    """:func:`pin_model` with operational frames ``link1..linkn`` (at ``S_i`` on joint i)
    and ``tool`` (link frame n moved by the spec's ``tool`` placements, URDF semantics);
    returns the model, its data and the frame ids in that order."""
    model, _ = pin_model(spec)
    ids = []
    afters = _afters(spec)
    for k, after in enumerate(afters, start=1):
        ids.append(model.addFrame(pin.Frame(f"link{k}", k, after, pin.FrameType.OP_FRAME)))
    tool = afters[-1] * _placement(spec.tool)
    ids.append(model.addFrame(pin.Frame("tool", spec.n, tool, pin.FrameType.OP_FRAME)))
    return model, model.createData(), ids


@dataclass(frozen=True)
class PinKinematics:
    """Pinocchio's kinematics of the link and tool frames at one state."""

    fk: np.ndarray              # (n+1, 4, 4): oMf of link1..linkn, tool
    jacobian: np.ndarray        # (6, n): computeFrameJacobian(tool, LOCAL_WORLD_ALIGNED)
    jacobian_dot_qd: np.ndarray  # (6,): getFrameClassicalAcceleration(tool, LWA) at qdd = 0


def pin_kinematics(model: pin.Model, data: pin.Data, ids, q, qd) -> PinKinematics:
    """forwardKinematics + updateFramePlacements, computeFrameJacobian and
    getFrameClassicalAcceleration (q̈ = 0), all in LOCAL_WORLD_ALIGNED."""
    q, qd = (np.asarray(x, dtype=float).reshape(model.nq) for x in (q, qd))
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    fk = np.array([data.oMf[i].homogeneous for i in ids])
    jacobian = pin.computeFrameJacobian(model, data, q, ids[-1], frame).reshape(6, model.nv)
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    accel = pin.getFrameClassicalAcceleration(model, data, ids[-1], frame)
    return PinKinematics(fk, jacobian, np.concatenate([accel.linear, accel.angular]))


@dataclass(frozen=True)
class PinResult:
    """Pinocchio's dynamics at one state (numpy arrays)."""

    tau: np.ndarray     # rnea(q, qd, qdd): M qdd + C qd + G (armature included, no friction)
    M: np.ndarray       # crba, symmetrised
    C: np.ndarray       # computeCoriolisMatrix
    G: np.ndarray       # computeGeneralizedGravity
    qdd_aba: np.ndarray  # aba(q, qd, tau) with the tau above: should give back qdd
    nle: np.ndarray     # nonLinearEffects = C qd + G


def pin_dynamics(model: pin.Model, data: pin.Data, q, qd, qdd) -> PinResult:
    """rnea, crba (symmetrised), computeCoriolisMatrix, computeGeneralizedGravity and aba."""
    q, qd, qdd = (np.asarray(x, dtype=float).reshape(model.nq) for x in (q, qd, qdd))
    tau = pin.rnea(model, data, q, qd, qdd).copy()
    M = pin.crba(model, data, q).copy()
    M = np.triu(M) + np.triu(M, 1).T           # crba fills the upper triangle
    C = pin.computeCoriolisMatrix(model, data, q, qd).copy()
    G = pin.computeGeneralizedGravity(model, data, q).copy()
    nle = pin.nonLinearEffects(model, data, q, qd).copy()
    qdd_aba = pin.aba(model, data, q, qd, tau).copy()
    return PinResult(tau=tau, M=M, C=C, G=G, qdd_aba=qdd_aba, nle=nle)
