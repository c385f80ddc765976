# Franka Emika Panda arm, serial chain panda_link0 -> panda_link8, links, joints and
# inertials only (the mount, hand and fingers are left out).
# Source: https://github.com/frankaemika/franka_ros commit c11f000c2737acc22ed8dfeff40555b2644a4294:
# franka_gazebo/test/launch/panda-gazebo.urdf. Its inertial values are not Franka's official ones: they are the
# identified parameters of C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano,
# A. De Luca, "Dynamic Identification of the Franka Emika Panda Robot With Retrieval
# of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4), 2019
# (as the source file says).
# Licence: Apache-2.0 (Copyright 2017 Franka Emika GmbH; see the source's LICENSE).
# Stripped by symdyn's tools/bundled_urdf.py; numbers unchanged.
#
# Imported by `symdyn import` from panda.urdf (URDF robot "panda"), the serial chain panda_link0 -> panda_link8.
# Joint i's frame is the previous link frame moved by its origin placements
# (xyz in m, then rpy in rad as Rz(yaw) Ry(pitch) Rx(roll)); the joint turns
# about / slides along its axis in that frame; com and inertia (kg m^2, about
# the centre of mass) are in the link frame unless inertia_rpy turns them.
# Fixed joints are merged into the moving body they carry; visual and
# collision geometry is ignored.
name: panda
description: >-
  Franka Emika Panda arm, serial chain panda_link0 -> panda_link8, links, joints and inertials only (the mount, hand and fingers are left out). Imported from panda.urdf (URDF robot "panda"), chain panda_link0 -> panda_link8.
convention: urdf
gravity: [0, 0, -9.81]          # m/s^2; a URDF gives none: -z of the base link "panda_link0"
links:
  - joint: revolute             # joint "panda_joint1" (revolute)
    origin:
      - {xyz: [0, 0, 0.333], rpy: [0, 0, 0]}   # joint "panda_joint1" <origin>
    axis: [0, 0, 1]              # joint "panda_joint1" <axis xyz>
    mass: 4.970684               # link "panda_link1" <inertial><mass value>
    com: [0.003875, 0.002081, -0.04762] # link "panda_link1" <inertial><origin xyz>
    inertia: [0.70337, 0.70661, 0.009117, -0.000139, 0.019169, 0.006772]   # link "panda_link1" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9671, 2.9671]    # joint "panda_joint1" <limit lower upper>
    velocity_limit: 2.5          # joint "panda_joint1" <limit velocity>
    torque_limit: 87             # joint "panda_joint1" <limit effort>
  - joint: revolute             # joint "panda_joint2" (revolute)
    origin:
      - {xyz: [0, 0, 0], rpy: [-pi/2, 0, 0]}   # joint "panda_joint2" <origin>; -1.57079632679 read as -pi/2
    axis: [0, 0, 1]              # joint "panda_joint2" <axis xyz>
    mass: 0.646926               # link "panda_link2" <inertial><mass value>
    com: [-0.003141, -0.02872, 0.003495] # link "panda_link2" <inertial><origin xyz>
    inertia: [0.007962, 0.02811, 0.025995, -0.003925, 0.000704, 0.010254]   # link "panda_link2" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-1.8326, 1.8326]    # joint "panda_joint2" <limit lower upper>
    velocity_limit: 2.5          # joint "panda_joint2" <limit velocity>
    torque_limit: 87             # joint "panda_joint2" <limit effort>
  - joint: revolute             # joint "panda_joint3" (revolute)
    origin:
      - {xyz: [0, -0.316, 0], rpy: [pi/2, 0, 0]}   # joint "panda_joint3" <origin>; 1.57079632679 read as pi/2
    axis: [0, 0, 1]              # joint "panda_joint3" <axis xyz>
    mass: 3.228604               # link "panda_link3" <inertial><mass value>
    com: [0.027518, 0.039252, -0.066502] # link "panda_link3" <inertial><origin xyz>
    inertia: [0.037242, 0.036155, 0.01083, -0.004761, -0.012805, -0.011396]   # link "panda_link3" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9671, 2.9671]    # joint "panda_joint3" <limit lower upper>
    velocity_limit: 2.5          # joint "panda_joint3" <limit velocity>
    torque_limit: 87             # joint "panda_joint3" <limit effort>
  - joint: revolute             # joint "panda_joint4" (revolute)
    origin:
      - {xyz: [0.0825, 0, 0], rpy: [pi/2, 0, 0]}   # joint "panda_joint4" <origin>; 1.57079632679 read as pi/2
    axis: [0, 0, 1]              # joint "panda_joint4" <axis xyz>
    mass: 3.587895               # link "panda_link4" <inertial><mass value>
    com: [-0.05317, 0.104419, 0.027454] # link "panda_link4" <inertial><origin xyz>
    inertia: [0.025853, 0.019552, 0.028323, 0.007796, 0.008641, -0.001332]   # link "panda_link4" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-3.1416, -0.4]      # joint "panda_joint4" <limit lower upper>
    velocity_limit: 2.5          # joint "panda_joint4" <limit velocity>
    torque_limit: 87             # joint "panda_joint4" <limit effort>
  - joint: revolute             # joint "panda_joint5" (revolute)
    origin:
      - {xyz: [-0.0825, 0.384, 0], rpy: [-pi/2, 0, 0]}   # joint "panda_joint5" <origin>; -1.57079632679 read as -pi/2
    axis: [0, 0, 1]              # joint "panda_joint5" <axis xyz>
    mass: 1.225946               # link "panda_link5" <inertial><mass value>
    com: [-0.011953, 0.041065, -0.038437] # link "panda_link5" <inertial><origin xyz>
    inertia: [0.035549, 0.029474, 0.008627, -0.002117, 0.000229, -0.004037]   # link "panda_link5" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-2.9671, 2.9671]    # joint "panda_joint5" <limit lower upper>
    velocity_limit: 3            # joint "panda_joint5" <limit velocity>
    torque_limit: 12             # joint "panda_joint5" <limit effort>
  - joint: revolute             # joint "panda_joint6" (revolute)
    origin:
      - {xyz: [0, 0, 0], rpy: [pi/2, 0, 0]}   # joint "panda_joint6" <origin>; 1.57079632679 read as pi/2
    axis: [0, 0, 1]              # joint "panda_joint6" <axis xyz>
    mass: 1.666555               # link "panda_link6" <inertial><mass value>
    com: [0.060149, -0.014117, -0.010517] # link "panda_link6" <inertial><origin xyz>
    inertia: [0.001964, 0.004354, 0.005433, 0.000109, 0.000341, -0.001158]   # link "panda_link6" <inertia> ixx iyy izz ixy iyz ixz
    limits: [-0.0873, 3.8223]    # joint "panda_joint6" <limit lower upper>
    velocity_limit: 3            # joint "panda_joint6" <limit velocity>
    torque_limit: 12             # joint "panda_joint6" <limit effort>
  - joint: revolute             # joint "panda_joint7" (revolute)
    origin:
      - {xyz: [0.088, 0, 0], rpy: [pi/2, 0, 0]}   # joint "panda_joint7" <origin>; 1.57079632679 read as pi/2
    axis: [0, 0, 1]              # joint "panda_joint7" <axis xyz>
    # links "panda_link7", "panda_link8" merged through fixed joint "panda_joint8": masses added, centre of mass and inertia
    # carried into this link frame (rotations, parallel-axis theorem), exact
    mass: 0.7355220001
    com: [3867742437/367761000050, -781859886/183880500025, 453059486447/7355220001000]
    inertia: [46028967134783763430636793/3677610000500000000000000000, 18437697921786645770688089/1838805000250000000000000000, 17707692520215826033680473/3677610000500000000000000000, -393504270049388589789469/919402500125000000000000000, -681277252610374392202029/919402500125000000000000000, -4398421560422392890132889/3677610000500000000000000000]
    limits: [-2.9671, 2.9671]    # joint "panda_joint7" <limit lower upper>
    velocity_limit: 3            # joint "panda_joint7" <limit velocity>
    torque_limit: 12             # joint "panda_joint7" <limit effort>
tool:                            # link "panda_link8" in the last link frame
  - {xyz: [0, 0, 0.107], rpy: [0, 0, 0]}   # fixed joint "panda_joint8" <origin>
