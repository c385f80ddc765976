"""The vocabulary of a robot spec: its fields, their allowed values and bounds."""

from __future__ import annotations

import re

import sympy as sp

ROBOT_NAME = re.compile(r"^[a-z][a-z0-9_]*$", re.ASCII)


ROBOT_NAME_LENGTH = 63


CONVENTIONS = ("standard", "modified", "urdf")


JOINTS = ("revolute", "prismatic")


TOP_FIELDS = ("name", "description", "convention", "gravity", "links", "parameters", "strict",
              "warning_note", "physical", "tool", "payload")


#: Fields of ``payload``: a rigid body fixed to the tool frame (com and inertia in tool axes).
PAYLOAD_FIELDS = ("mass", "com", "inertia")


#: ``physical: check`` (default): a non-physical inertia is an error; ``warn``: loaded with
#: a loud warning, for inverse dynamics and energy only (forward dynamics refuses it).
PHYSICAL_MODES = ("check", "warn")


LINK_FIELDS = ("joint", "a", "alpha", "d", "theta", "mass", "com", "inertia", "motor",
               "friction", "limits", "velocity_limit", "torque_limit", "point_masses",
               "actuator")


#: Fields of a link in a ``convention: urdf`` spec (joint placement instead of DH).
PLACEMENT_FIELDS = ("joint", "origin", "axis", "mass", "com", "inertia", "inertia_rpy",
                    "motor", "friction", "limits", "velocity_limit", "torque_limit",
                    "point_masses", "actuator")


DH_FIELDS = ("a", "alpha", "d", "theta")


INERTIAL_FIELDS = ("m", "cx", "cy", "cz", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")


DEFAULT_GRAVITY = (sp.Integer(0), sp.Integer(0), sp.Rational(-981, 100))


#: Longest spec accepted, in characters (a 7-link spec is a few kilobytes).
MAX_SPEC_CHARS = 1_000_000


#: Most links a spec may have (closed-form dynamics of more joints is out of reach anyway).
MAX_LINKS = 100


INERTIA_NAMES = ("Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Ixz")


XYZ = ("x", "y", "z")


# ----------------------------------------------------- actuator (DC motor) block
#: Fields of ``actuator``, in the order of :class:`ActuatorSpec`, with their units.
ACTUATOR_FIELDS = ("R", "L", "Kt", "Kb", "Jm", "gear")


ACTUATOR_UNITS = {"R": "ohm", "L": "H", "Kt": "N*m/A", "Kb": "V*s/rad", "Jm": "kg*m^2",
                  "gear": "motor turns per joint turn"}
