"""A commented robot-spec template for ``symdyn new NAME``.

The template is a working example, not a form with blanks: a planar arm of uniform
rods, one per link, that loads and passes ``symdyn check`` as written. Every field
carries a comment with its meaning and unit, and the optional fields (motor, friction,
limits, free parameters, strict) are shown commented out with valid example values, so
a user edits numbers instead of guessing a syntax.
"""

from __future__ import annotations

from symdyn.errors import SpecError
from symdyn.robot.expressions import RESERVED_NAMES
from symdyn.robot.fields import CONVENTIONS, ROBOT_NAME

__all__ = ["spec_template", "LINK_LENGTH", "LINK_MASS", "LINK_RADIUS"]

#: The example arm: every link a uniform solid rod of this length (m), mass (kg), radius (m).
LINK_LENGTH, LINK_MASS, LINK_RADIUS = "0.4", "3", "0.02"

_HEADER = """\
# Robot spec for symdyn: a Denavit-Hartenberg table and the inertial parameters of
# each link. As written this is an EXAMPLE that works: a planar arm of {links} uniform
# rod(s), {length} m long, {mass} kg, radius {radius} m, moving in a vertical plane. Check it,
# then replace the values with your robot's:
#   symdyn check {name}.yaml
#
# Values are numbers (read as exact rationals: 0.4318 is 2159/5000), arithmetic
# expressions (pi/2, 2*0.4, sqrt(2)/2, 3*0.4**2/12) or names of free parameters.
# A name is a free parameter of the model and of the generated code only if it is
# listed in `parameters:` below (a name that is not listed is an error, so a typo
# cannot pass as a parameter). Units: m, rad, kg, kg*m^2.
name: {name}
description: >-
  Example planar {links}R arm written by symdyn new: uniform rods of {length} m and {mass} kg.
  Say here what the robot is and where every number comes from (datasheet, CAD
  model, identification experiment, paper and table).
# standard: Rz(theta) Tz(d) Tx(a) Rx(alpha), joint i moves about z_(i-1) (Paul, Corke);
#           frame i sits at the far end of link i.
# modified: Rx(alpha) Tx(a) Rz(theta) Tz(d), joint i moves about z_i (Craig, Khalil);
#           row i then holds a_(i-1) and alpha_(i-1), and frame i sits at joint i.
convention: {convention}
gravity: [0, -9.81, 0]           # gravitational acceleration in the base frame, m/s^2
# parameters: [l1, m1]           # free parameters: the names used in values (e.g. a: l1)
# parameters: symbolic           # or: all 10 inertial parameters of every link symbolic
# strict: true                   # physically doubtful inertias become errors, not warnings
links:
"""

_LINK = """\
  - joint: revolute              # link {index}: revolute | prismatic
    a: {a:<26}# m, link length{a_note}
    alpha: 0                     # rad, link twist (e.g. pi/2, -pi/2, 0)
    d: 0                         # m, link offset (prismatic: constant added to q)
    theta: 0                     # rad, joint angle offset (revolute: constant added to q)
    mass: {mass:<23}# kg
    com: {com:<24}# m, centre of mass in link frame {index}{com_note}
    # kg*m^2, [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] about the centre of mass, frame {index} axes
    # (a solid rod along x: Ixx = m r^2/2, Iyy = Izz = m (3 r^2 + l^2)/12)
    inertia: [{ixx}, {iyy}, {iyy}, 0, 0, 0]
    # motor: {{inertia: 200e-6, gear: 100}}             # armature Jm (kg*m^2), gear ratio G
    # friction: {{viscous: 1e-3, coulomb: [0.2, -0.2]}} # motor side: B, [Tc+, Tc-]
    # limits: [-pi, pi]                                 # rad (m for prismatic)
    # velocity_limit: 3.0                               # |qd| bound, rad/s (m/s)
    # torque_limit: 50                                  # |tau| bound, N*m (N), joint side
"""


def spec_template(name: str, links: int = 2, convention: str = "standard") -> str:
    """Text of a commented spec of an example planar arm with *links* links.

    Parameters
    ----------
    name : str
        Robot name, an identifier ``[a-z][a-z0-9_]*``.
    links : int
        Number of links (1 to 100).
    convention : {"standard", "modified"}
        Both conventions describe the same arm (the same dynamics).

    Raises
    ------
    SpecError
        For a name that is not an identifier, a bad link count or convention.

    Examples
    --------
    >>> from symdyn.robot.reader import load_spec_text
    >>> robot = load_spec_text(spec_template("myarm", links=3), source="myarm.yaml")
    >>> robot.name, robot.n, robot.joint_types, robot.params, robot.warnings
    ('myarm', 3, 'RRR', (), ())
    """
    if not ROBOT_NAME.match(name) or name in RESERVED_NAMES:
        raise SpecError(f"robot name {name!r} must be an identifier [a-z][a-z0-9_]* and not "
                        "a reserved word (it is used in file and C symbol names)")
    if convention not in CONVENTIONS:
        raise SpecError(f"convention must be one of {', '.join(CONVENTIONS)}, got {convention!r}")
    if not 1 <= links <= 100:
        raise SpecError(f"a robot has 1 to 100 links, got {links}")
    length, mass, radius = LINK_LENGTH, LINK_MASS, LINK_RADIUS
    ixx = f"{mass}*{radius}**2/2"
    iyy = f"{mass}*(3*{radius}**2 + {length}**2)/12"
    rows = []
    for k in range(1, links + 1):
        if convention == "standard":   # frame k at the far end of link k: x_k along the link
            a, a_note = length, ""
            com, com_note = f"[-{length}/2, 0, 0]", " (mid-rod)"
        else:                          # frame k at joint k; row k holds a_(k-1)
            a, a_note = ("0", " (modified: a_0, base to joint 1)") if k == 1 else \
                (length, f" (modified: a_{k - 1}, length of link {k - 1})")
            com, com_note = f"[{length}/2, 0, 0]", " (mid-rod)"
        rows.append(_LINK.format(index=k, a=a, a_note=a_note, mass=mass, com=com,
                                 com_note=com_note, ixx=ixx, iyy=iyy))
    return _HEADER.format(name=name, convention=convention, links=links, length=length,
                          mass=mass, radius=radius) + "".join(rows)
