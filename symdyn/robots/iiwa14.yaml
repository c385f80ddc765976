# KUKA LBR iiwa 14 R820, serial chain iiwa_link_0 -> iiwa_link_ee, links, joints and
# inertials only.
# Source: https://github.com/IFL-CAMP/iiwa_stack commit 44f9d13c1b444d5dc9fd3e43ba60b7d3b2ea2bbb:
# iiwa_description/urdf/iiwa14.xacro (robot_name "iiwa"), expanded: PI/2 and PI in
# double precision, limits -+deg*PI/180, effort 300, velocity 10 (the xacro's
# max_effort and max_velocity). The inertial values are the package's estimates,
# not KUKA data.
# Licence: BSD-2-Clause (Copyright (c) 2016-2019, Salvatore Virga, Marco Esposito,
# Technische Universitaet Muenchen; see the source's LICENSE).
# Expanded by symdyn's tools/bundled_urdf.py.
#
# Imported by `symdyn import` from iiwa14.urdf (URDF robot "iiwa14"), the serial chain iiwa_link_0 -> iiwa_link_ee.
# Joint i's frame is the previous link frame moved by its origin placements
# (xyz in m, then rpy in rad as Rz(yaw) Ry(pitch) Rx(roll)); the joint turns
# about / slides along its axis in that frame; com and inertia (kg m^2, about
# the centre of mass) are in the link frame unless inertia_rpy turns them.
# Fixed joints are merged into the moving body they carry; visual and
# collision geometry is ignored.
name: iiwa14
description: >-
  KUKA LBR iiwa 14 R820, serial chain iiwa_link_0 -> iiwa_link_ee, links, joints and inertials only. Imported from iiwa14.urdf (URDF robot "iiwa14"), chain iiwa_link_0 -> iiwa_link_ee.
convention: urdf
gravity: [0, 0, -9.81]          # m/s^2; a URDF gives none: -z of the base link "iiwa_link_0"
links:
  - joint: revolute             # joint "iiwa_joint_1" (revolute)
    origin:
      - {xyz: [0, 0, 0.1575], rpy: [0, 0, 0]}   # joint "iiwa_joint_1" <origin>
    axis: [0, 0, 1]              # joint "iiwa_joint_1" <axis xyz>
    mass: 4                      # link "iiwa_link_1" <inertial><mass value>
    com: [0, -0.03, 0.12]        # link "iiwa_link_1" <inertial><origin xyz>
    inertia: [0.1, 0.09, 0.02, 0, 0, 0]   # link "iiwa_link_1" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9670597283903604, 2.9670597283903604] # joint "iiwa_joint_1" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_1" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_1" <limit effort>
  - joint: revolute             # joint "iiwa_joint_2" (revolute)
    origin:
      - {xyz: [0, 0, 0.2025], rpy: [pi/2, 0, pi]}   # joint "iiwa_joint_2" <origin>; 1.5707963267948966 read as pi/2, 3.141592653589793 read as pi
    axis: [0, 0, 1]              # joint "iiwa_joint_2" <axis xyz>
    mass: 4                      # link "iiwa_link_2" <inertial><mass value>
    com: [0.0003, 0.059, 0.042]  # link "iiwa_link_2" <inertial><origin xyz>
    inertia: [0.05, 0.018, 0.044, 0, 0, 0]   # link "iiwa_link_2" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.0943951023931953, 2.0943951023931953] # joint "iiwa_joint_2" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_2" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_2" <limit effort>
  - joint: revolute             # joint "iiwa_joint_3" (revolute)
    origin:
      - {xyz: [0, 0.2045, 0], rpy: [pi/2, 0, pi]}   # joint "iiwa_joint_3" <origin>; 1.5707963267948966 read as pi/2, 3.141592653589793 read as pi
    axis: [0, 0, 1]              # joint "iiwa_joint_3" <axis xyz>
    mass: 3                      # link "iiwa_link_3" <inertial><mass value>
    com: [0, 0.03, 0.13]         # link "iiwa_link_3" <inertial><origin xyz>
    inertia: [0.08, 0.075, 0.01, 0, 0, 0]   # link "iiwa_link_3" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9670597283903604, 2.9670597283903604] # joint "iiwa_joint_3" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_3" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_3" <limit effort>
  - joint: revolute             # joint "iiwa_joint_4" (revolute)
    origin:
      - {xyz: [0, 0, 0.2155], rpy: [pi/2, 0, 0]}   # joint "iiwa_joint_4" <origin>; 1.5707963267948966 read as pi/2
    axis: [0, 0, 1]              # joint "iiwa_joint_4" <axis xyz>
    mass: 2.7                    # link "iiwa_link_4" <inertial><mass value>
    com: [0, 0.067, 0.034]       # link "iiwa_link_4" <inertial><origin xyz>
    inertia: [0.03, 0.01, 0.029, 0, 0, 0]   # link "iiwa_link_4" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.0943951023931953, 2.0943951023931953] # joint "iiwa_joint_4" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_4" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_4" <limit effort>
  - joint: revolute             # joint "iiwa_joint_5" (revolute)
    origin:
      - {xyz: [0, 0.1845, 0], rpy: [-pi/2, pi, 0]}   # joint "iiwa_joint_5" <origin>; -1.5707963267948966 read as -pi/2, 3.141592653589793 read as pi
    axis: [0, 0, 1]              # joint "iiwa_joint_5" <axis xyz>
    mass: 1.7                    # link "iiwa_link_5" <inertial><mass value>
    com: [0.0001, 0.021, 0.076]  # link "iiwa_link_5" <inertial><origin xyz>
    inertia: [0.02, 0.018, 0.005, 0, 0, 0]   # link "iiwa_link_5" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9670597283903604, 2.9670597283903604] # joint "iiwa_joint_5" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_5" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_5" <limit effort>
  - joint: revolute             # joint "iiwa_joint_6" (revolute)
    origin:
      - {xyz: [0, 0, 0.2155], rpy: [pi/2, 0, 0]}   # joint "iiwa_joint_6" <origin>; 1.5707963267948966 read as pi/2
    axis: [0, 0, 1]              # joint "iiwa_joint_6" <axis xyz>
    mass: 1.8                    # link "iiwa_link_6" <inertial><mass value>
    com: [0, 0.0006, 0.0004]     # link "iiwa_link_6" <inertial><origin xyz>
    inertia: [0.005, 0.0036, 0.0047, 0, 0, 0]   # link "iiwa_link_6" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.0943951023931953, 2.0943951023931953] # joint "iiwa_joint_6" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_6" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_6" <limit effort>
  - joint: revolute             # joint "iiwa_joint_7" (revolute)
    origin:
      - {xyz: [0, 0.081, 0], rpy: [-pi/2, pi, 0]}   # joint "iiwa_joint_7" <origin>; -1.5707963267948966 read as -pi/2, 3.141592653589793 read as pi
    axis: [0, 0, 1]              # joint "iiwa_joint_7" <axis xyz>
    mass: 0.3                    # link "iiwa_link_7" <inertial><mass value>
    com: [0, 0, 0.02]            # link "iiwa_link_7" <inertial><origin xyz>
    inertia: [0.001, 0.001, 0.001, 0, 0, 0]   # link "iiwa_link_7" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-3.0543261909900763, 3.0543261909900763] # joint "iiwa_joint_7" <limit lower upper>
    velocity_limit: 10           # joint "iiwa_joint_7" <limit velocity>
    torque_limit: 300            # joint "iiwa_joint_7" <limit effort>
tool:                            # link "iiwa_link_ee" in the last link frame
  - {xyz: [0, 0, 0.045], rpy: [0, 0, 0]}   # fixed joint "iiwa_joint_ee" <origin>
