# UR5e, serial chain base_link -> tool0, links, joints and inertials only.
# Source: https://github.com/UniversalRobots/Universal_Robots_ROS2_Description
# commit 2221ec0f720fb1af99339eb891639b499b62f1da: urdf/ur_macro.xacro (joint layout, base_link_inertia
# turn of pi, wrist_3 -> flange -> tool0), config/ur5e/default_kinematics.yaml
# (joint origins), config/ur5e/physical_parameters.yaml (masses, centres of
# mass, inertia rotations and tensors), joint limits of config/ur5e/joint_limits.yaml
# (+-360 deg, elbow +-180 deg), efforts 150/150/150/28/28/28 N m.
# Licence: BSD-3-Clause (Copyright (c) 2021, Universal Robots A/S; see the source's LICENSE).
# Expanded by symdyn's tools/bundled_urdf.py. Calibration angles within 1e-9 rad of a
# multiple of pi/2 (1.570796327, 1.570796326589793) are written as that multiple in double
# precision; all other numbers are the source's.
#
# Imported by `symdyn import` from ur5e.urdf (URDF robot "ur5e"), the serial chain base_link -> tool0.
# Joint i's frame is the previous link frame moved by its origin placements
# (xyz in m, then rpy in rad as Rz(yaw) Ry(pitch) Rx(roll)); the joint turns
# about / slides along its axis in that frame; com and inertia (kg m^2, about
# the centre of mass) are in the link frame unless inertia_rpy turns them.
# Fixed joints are merged into the moving body they carry; visual and
# collision geometry is ignored.
name: ur5e
description: >-
  UR5e, serial chain base_link -> tool0, links, joints and inertials only. Imported from ur5e.urdf (URDF robot "ur5e"), chain base_link -> tool0.
convention: urdf
gravity: [0, 0, -9.81]          # m/s^2; a URDF gives none: -z of the base link "base_link"
links:
  - joint: revolute             # joint "shoulder_pan_joint" (revolute)
    origin:
      - {xyz: [0, 0, 0], rpy: [0, 0, pi]}   # fixed joint "base_link-base_link_inertia" <origin>; 3.141592653589793 read as pi
      - {xyz: [0, 0, 0.1625], rpy: [0, 0, 0]}   # joint "shoulder_pan_joint" <origin>
    axis: [0, 0, 1]              # joint "shoulder_pan_joint" <axis xyz>
    mass: 3.761                  # link "shoulder_link" <inertial><mass value>
    com: [0, -0.00193, -0.02561] # link "shoulder_link" <inertial><origin xyz>
    inertia: [0.010267499999999999, 0.010267499999999999, 0.00666, 0, 0, 0]   # link "shoulder_link" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-6.283185307179586, 6.283185307179586] # joint "shoulder_pan_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "shoulder_pan_joint" <limit velocity>
    torque_limit: 150            # joint "shoulder_pan_joint" <limit effort>
  - joint: revolute             # joint "shoulder_lift_joint" (revolute)
    origin:
      - {xyz: [0, 0, 0], rpy: [pi/2, 0, 0]}   # joint "shoulder_lift_joint" <origin>; 1.5707963267948966 read as pi/2
    axis: [0, 0, 1]              # joint "shoulder_lift_joint" <axis xyz>
    mass: 8.058                  # link "upper_arm_link" <inertial><mass value>
    com: [-0.2125, 0, 0.11336]   # link "upper_arm_link" <inertial><origin xyz>
    inertia: [0.13388583541666665, 0.13388583541666665, 0.0151074, 0, 0, 0]   # link "upper_arm_link" <inertia> ixx iyy izz ixy iyz ixz
    inertia_rpy: [0, pi/2, 0]   # link "upper_arm_link" <inertial><origin rpy>; 1.5707963267948966 read as pi/2
    limits: [-6.283185307179586, 6.283185307179586] # joint "shoulder_lift_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "shoulder_lift_joint" <limit velocity>
    torque_limit: 150            # joint "shoulder_lift_joint" <limit effort>
  - joint: revolute             # joint "elbow_joint" (revolute)
    origin:
      - {xyz: [-0.425, 0, 0], rpy: [0, 0, 0]}   # joint "elbow_joint" <origin>
    axis: [0, 0, 1]              # joint "elbow_joint" <axis xyz>
    mass: 2.846                  # link "forearm_link" <inertial><mass value>
    com: [-0.2422, 0, 0.0265]    # link "forearm_link" <inertial><origin xyz>
    inertia: [0.03120936758333333, 0.03120936758333333, 0.004095, 0, 0, 0]   # link "forearm_link" <inertia> ixx iyy izz ixy iyz ixz
    inertia_rpy: [0, pi/2, 0]   # link "forearm_link" <inertial><origin rpy>; 1.5707963267948966 read as pi/2
    limits: [-3.141592653589793, 3.141592653589793] # joint "elbow_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "elbow_joint" <limit velocity>
    torque_limit: 150            # joint "elbow_joint" <limit effort>
  - joint: revolute             # joint "wrist_1_joint" (revolute)
    origin:
      - {xyz: [-0.3922, 0, 0.1333], rpy: [0, 0, 0]}   # joint "wrist_1_joint" <origin>
    axis: [0, 0, 1]              # joint "wrist_1_joint" <axis xyz>
    mass: 1.37                   # link "wrist_1_link" <inertial><mass value>
    com: [0, -0.01634, -0.0018]  # link "wrist_1_link" <inertial><origin xyz>
    inertia: [0.0025599, 0.0025599, 0.0021942, 0, 0, 0]   # link "wrist_1_link" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-6.283185307179586, 6.283185307179586] # joint "wrist_1_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "wrist_1_joint" <limit velocity>
    torque_limit: 28             # joint "wrist_1_joint" <limit effort>
  - joint: revolute             # joint "wrist_2_joint" (revolute)
    origin:
      - {xyz: [0, -0.0997, -0.00000000002044881182297852], rpy: [pi/2, 0, 0]}   # joint "wrist_2_joint" <origin>; 1.5707963267948966 read as pi/2
    axis: [0, 0, 1]              # joint "wrist_2_joint" <axis xyz>
    mass: 1.3                    # link "wrist_2_link" <inertial><mass value>
    com: [0, 0.01634, -0.0018]   # link "wrist_2_link" <inertial><origin xyz>
    inertia: [0.0025599, 0.0025599, 0.0021942, 0, 0, 0]   # link "wrist_2_link" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-6.283185307179586, 6.283185307179586] # joint "wrist_2_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "wrist_2_joint" <limit velocity>
    torque_limit: 28             # joint "wrist_2_joint" <limit effort>
  - joint: revolute             # joint "wrist_3_joint" (revolute)
    origin:
      - {xyz: [0, 0.0996, -0.00000000002042830148012698], rpy: [pi/2, pi, pi]}   # joint "wrist_3_joint" <origin>; 1.5707963267948966 read as pi/2, 3.141592653589793 read as pi
    axis: [0, 0, 1]              # joint "wrist_3_joint" <axis xyz>
    mass: 0.365                  # link "wrist_3_link" <inertial><mass value>
    com: [0, 0, -0.001159]       # link "wrist_3_link" <inertial><origin xyz>
    inertia: [0.00009890414008333333, 0.00009890414008333333, 0.0001321171875, 0, 0, 0]   # link "wrist_3_link" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-6.283185307179586, 6.283185307179586] # joint "wrist_3_joint" <limit lower upper>
    velocity_limit: 3.141592653589793 # joint "wrist_3_joint" <limit velocity>
    torque_limit: 28             # joint "wrist_3_joint" <limit effort>
tool:                            # link "tool0" in the last link frame
  - {xyz: [0, 0, 0], rpy: [0, -pi/2, -pi/2]}   # fixed joint "wrist_3-flange" <origin>; -1.5707963267948966 read as -pi/2
  - {xyz: [0, 0, 0], rpy: [pi/2, 0, pi/2]}   # fixed joint "flange-tool0" <origin>; 1.5707963267948966 read as pi/2
