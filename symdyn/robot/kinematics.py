"""Link transforms, forward kinematics and COM Jacobians, for DH tables and joint placements.

Every joint is a fixed transform followed by a turn about (or a slide along) a
unit axis. Standard and modified DH are two ways of writing the fixed part, with
the axis z; a ``convention: urdf`` spec writes it as a chain of ``(xyz, rpy)``
placements and gives the axis in the joint frame:

* urdf: ``A_i = T(xyz_1) R(rpy_1) … T(xyz_k) R(rpy_k) · J(axis, q)``, with
  ``J`` the rotation by q about the axis (revolute) or the translation by
  q·axis (prismatic); frame i is the joint frame moved with the joint, so the
  joint axis is fixed in it (like modified DH).

DH conventions follow Corke's Robotics Toolbox:

* standard (distal): ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``, joint i
  moves about/along ``z_{i-1}``;
* modified (proximal, Craig): ``A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``,
  joint i moves about/along ``z_i``; row i of the spec holds ``a_{i-1}, alpha_{i-1}``.

A revolute joint adds q to theta, a prismatic one adds q to d.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import sympy as sp

from symdyn.robot.placement import axis_rotation, homogeneous, product, rpy_matrix
from symdyn.robot.spec import LinkSpec, RobotSpec

__all__ = ["rot_x", "rot_z", "link_transform", "joint_variables", "forward_kinematics",
           "Kinematics", "com_jacobians", "point_jacobians", "fixed_placement", "tool_transform"]


def rot_x(angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix about x."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_z(angle: sp.Expr) -> sp.Matrix:
    """Rotation matrix about z."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _homogeneous(rotation: sp.Matrix, translation: sp.Matrix) -> sp.Matrix:
    return homogeneous(rotation, translation)


def joint_variables(link: LinkSpec, qi: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    """The (theta, d) of a link with joint value ``qi`` added to the right one."""
    if link.is_revolute:
        return link.theta + qi, link.d
    return link.theta, link.d + qi


def link_transform(link: LinkSpec, qi: sp.Expr, convention: str,
                   cos_sin: tuple[sp.Expr, sp.Expr] | None = None) -> sp.Matrix:
    """Homogeneous transform of frame i in frame i-1.

    Parameters
    ----------
    link : LinkSpec
    qi : sympy.Expr
        The joint variable.
    convention : {"standard", "modified", "urdf"}
    cos_sin : tuple, optional
        For a revolute joint: expressions (for instance plain symbols) to use
        for cos and sin of the total joint angle theta + q, so that the result
        is a polynomial in them.

    Examples
    --------
    >>> from symdyn.robot.spec import LinkSpec
    >>> q = sp.Symbol("q")
    >>> link = LinkSpec("revolute", a=1, alpha=0, d=0, theta=0, mass=0, com=(0, 0, 0),
    ...                 inertia=(0,) * 6)
    >>> link_transform(link, q, "standard")[:2, 3].T
    Matrix([[cos(q), sin(q)]])
    """
    if convention == "urdf":
        return product(fixed_placement(link), _joint_motion(link, qi, cos_sin))
    theta, d = joint_variables(link, qi)
    a, alpha = sp.sympify(link.a), sp.sympify(link.alpha)
    if cos_sin is not None and link.is_revolute:
        cos_t, sin_t = cos_sin
    else:
        cos_t, sin_t = sp.cos(theta), sp.sin(theta)
    rz = sp.Matrix([[cos_t, -sin_t, 0], [sin_t, cos_t, 0], [0, 0, 1]])
    if convention == "standard":
        rotation = rz * rot_x(alpha)
        translation = sp.Matrix([a * cos_t, a * sin_t, d])
    elif convention == "modified":
        rotation = rot_x(alpha) * rz
        translation = sp.Matrix([a, -sp.sin(alpha) * d, sp.cos(alpha) * d])
    else:
        raise ValueError(f"unknown convention {convention!r}")
    return _homogeneous(rotation, translation)


def fixed_placement(link: LinkSpec) -> sp.Matrix:
    """The fixed part of a ``convention: urdf`` link's transform (parent frame → joint frame).

    Examples
    --------
    >>> from symdyn.robot.spec import LinkSpec
    >>> link = LinkSpec("revolute", a=0, alpha=0, d=0, theta=0, mass=0, com=(0, 0, 0),
    ...                 inertia=(0,) * 6, origin=(((1, 0, 0), (0, 0, sp.pi / 2)),),
    ...                 axis=(0, 0, 1))
    >>> fixed_placement(link)[:3, :]
    Matrix([
    [0, -1, 0, 1],
    [1,  0, 0, 0],
    [0,  0, 1, 0]])
    """
    return _fixed_placement(link.origin or ())


def tool_transform(robot: RobotSpec) -> sp.Matrix:
    """The tool frame in link frame n (the spec's ``tool``; the identity without one).

    Examples
    --------
    >>> from symdyn.robot.loader import load_robot
    >>> from dataclasses import replace
    >>> arm = replace(load_robot("twolink"), tool=(((0, 0, sp.Rational(1, 10)), (0, 0, 0)),))
    >>> tool_transform(arm)[:3, 3].T
    Matrix([[0, 0, 1/10]])
    """
    return _fixed_placement(robot.tool)


@functools.lru_cache(maxsize=1024)
def _fixed_placement(origin: tuple) -> sp.Matrix:
    return product(sp.eye(4), *(homogeneous(rpy_matrix(rpy), xyz) for xyz, rpy in origin))


def _joint_motion(link: LinkSpec, qi: sp.Expr, cos_sin=None) -> sp.Matrix:
    """The joint's own motion: a turn by qi about the axis, or a slide by qi along it."""
    if link.is_revolute:
        cos_t, sin_t = cos_sin if cos_sin is not None else (sp.cos(qi), sp.sin(qi))
        return homogeneous(axis_rotation(link.axis, cos_t, sin_t), (0, 0, 0))
    return homogeneous(sp.eye(3), [a * qi for a in link.axis])


@dataclass(frozen=True)
class Kinematics:
    """Forward kinematics of every link frame and centre of mass, in the base frame.

    Attributes
    ----------
    transforms : tuple of sympy.Matrix
        ``T_0i`` for i = 1..n (4×4).
    com_positions : tuple of sympy.Matrix
        Base-frame position of each link's centre of mass (3×1).
    axes : tuple of sympy.Matrix
        Base-frame unit vector of each joint's axis (3×1).
    axis_points : tuple of sympy.Matrix
        A base-frame point on each joint's axis (3×1).
    """

    transforms: tuple[sp.Matrix, ...]
    com_positions: tuple[sp.Matrix, ...]
    axes: tuple[sp.Matrix, ...]
    axis_points: tuple[sp.Matrix, ...]


def forward_kinematics(robot: RobotSpec, q: sp.Matrix,
                       cos_sin: list[tuple[sp.Expr, sp.Expr]] | None = None) -> Kinematics:
    """Link frames, centres of mass and joint axes in the base frame.

    ``cos_sin[i]``, if given, replaces cos and sin of revolute joint i's total
    angle (see :func:`link_transform`).
    """
    transforms, coms, axes, points = [], [], [], []
    current = sp.eye(4)
    for index, (link, qi) in enumerate(zip(robot.links, q)):
        previous = current
        local = link_transform(link, qi, robot.convention,
                               cos_sin[index] if cos_sin else None)
        current = previous * local
        if robot.convention == "standard":
            axis_frame = previous
        elif robot.convention == "urdf":
            # the axis is fixed in frame i and passes through its origin
            axis_frame = None
        else:
            # The joint of a modified-DH link acts about z_i, i.e. after Rx(alpha) Tx(a).
            axis_frame = previous * _homogeneous(rot_x(link.alpha),
                                                 sp.Matrix([link.a, 0, 0]))
        transforms.append(current)
        coms.append(current[:3, :3] * sp.Matrix(link.com) + current[:3, 3])
        if axis_frame is None:
            axes.append(current[:3, :3] * sp.Matrix(link.axis))
            points.append(current[:3, 3])
        else:
            axes.append(axis_frame[:3, 2])
            points.append(axis_frame[:3, 3])
    return Kinematics(tuple(transforms), tuple(coms), tuple(axes), tuple(points))


def com_jacobians(robot: RobotSpec, q: sp.Matrix, kin: Kinematics | None = None,
                  ) -> tuple[tuple[sp.Matrix, ...], tuple[sp.Matrix, ...]]:
    """Linear and angular Jacobians (3×n each) of every link's centre of mass.

    Built geometrically from the joint axes: column j of link i's linear Jacobian
    is ``z_j × (p_ci − o_j)`` for a revolute joint j ≤ i and ``z_j`` for a
    prismatic one; its angular Jacobian column is ``z_j`` or zero.
    """
    kin = kin or forward_kinematics(robot, q)
    pairs = [point_jacobians(robot, kin, i, kin.com_positions[i]) for i in range(robot.n)]
    return tuple(p[0] for p in pairs), tuple(p[1] for p in pairs)


def point_jacobians(robot: RobotSpec, kin: Kinematics, i: int, position: sp.Matrix,
                    ) -> tuple[sp.Matrix, sp.Matrix]:
    """Linear and angular Jacobians (3×n) of a point fixed in link frame i (0-based).

    *position* is the point in the base frame (see :func:`com_jacobians`).
    """
    n = robot.n
    jv = sp.zeros(3, n)
    jw = sp.zeros(3, n)
    for j in range(i + 1):
        axis = kin.axes[j]
        if robot.links[j].is_revolute:
            jv[:, j] = axis.cross(position - kin.axis_points[j])
            jw[:, j] = axis
        else:
            jv[:, j] = axis
    return jv, jw
