<?xml version="1.0"?>
<!--
  barrett_bh280: Barrett BH8-280 hand, underactuated (8 joint coordinates, 4 independent:
  spread bh_j11, and the three proximal joints bh_j12, bh_j22, bh_j32), for the frogger grasp
  server. A floating base is declared in barrett_bh280.hand.json.

  Frames, joint axes, limits, masses and inertias follow the FRoGGeR authors' bh280 model, which
  we rewrote as our own URDF with identical link/joint names and link frames. Couplings are URDF
  <mimic> joints, q_follower = multiplier * q_leader + offset:
    bh_j21 = bh_j11 (the two spreading fingers turn symmetrically),
    bh_jk3 = 0.3442622950819672 * bh_jk2 (= 0.84 / 2.44: each distal joint follows its
    proximal joint over their full ranges).

  Collision geometry: palm and spread knuckles are the reference's primitives. The reference has
  only meshes for the finger links; we approximate them by capsules (our choice, checked against
  the reference inertias, not against the meshes, which are not available):
    proximal links: a capsule of radius 0.0105 m along the link's -x axis covering the
      0.0699 m between the two finger joints (ends rounded around the joint axes);
    distal links: a capsule of radius 0.009 m from the distal joint toward the fingertip, bent
      42 deg toward the link's +y (inner, grasp) side, ending 0.050 m from the joint axis (the
      fingertip bend and length of the BarrettHand's published kinematics; the reference distal
      centre of mass lies in the same 43 deg direction).
  In every finger link frame, +y is the inner (grasp) side and positive joint motion closes the
  finger toward it. Capsule encoding: a <collision> whose name starts with "capsule" with a
  <cylinder radius="r" length="L"/> is a segment of length L along the collision frame's z axis,
  centred at its origin, swept by a sphere of radius r. Other cylinders are plain cylinders.
  Units: m, rad, kg, kg m^2, N m, rad/s. No visual meshes.
-->
<robot name="barrett_bh280">
  <!-- palm; origin at the wrist mount, +z out of the palm face (grasp side, surface at z = 0.0795); at q = 0 the fingers lie flat, 1 and 2 pointing +y, 3 pointing -y -->
  <link name="bh_palm">
    <inertial>
      <origin xyz="0 -0.0039272 0.040712" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0010893" ixy="0" ixz="0" iyy="0.00097721" iyz="8.6359e-05" izz="0.0010579"/>
    </inertial>
    <collision name="bh_palm_cylinder_1">
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.045" length="0.066"/>
      </geometry>
    </collision>
    <collision name="bh_palm_box_1">
      <origin xyz="0 0 0.07275" rpy="0 0 0"/>
      <geometry>
        <box size="0.09 0.052 0.0135"/>
      </geometry>
    </collision>
    <collision name="bh_palm_box_2">
      <origin xyz="0 -0.0275 0.05375" rpy="0 0 0"/>
      <geometry>
        <box size="0.025 0.075 0.0245"/>
      </geometry>
    </collision>
    <collision name="bh_palm_cylinder_2">
      <origin xyz="0 -0.05 0.0755" rpy="0 1.5707963267949 0"/>
      <geometry>
        <cylinder radius="0.015" length="0.025"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== finger 1 ===== -->
  <joint name="bh_j11_joint" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_finger_11"/>
    <origin xyz="0.025 0 0.0415" rpy="0 0 -1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.1416" effort="30" velocity="2"/>
  </joint>
  <!-- finger 1: spread knuckle -->
  <link name="bh_finger_11">
    <inertial>
      <origin xyz="-0.033751 0 0.018292" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.9875e-05" ixy="0" ixz="9.8185e-06" iyy="6.0239e-05" iyz="0" izz="5.0781e-05"/>
    </inertial>
    <collision name="bh_finger_11_box_1">
      <origin xyz="-0.0275 0 0.01225" rpy="0 0 1.57079632679"/>
      <geometry>
        <box size="0.025 0.075 0.0245"/>
      </geometry>
    </collision>
    <collision name="bh_finger_11_cylinder_1">
      <origin xyz="-0.05 0 0.034" rpy="0 1.5707963267949 1.57079632679"/>
      <geometry>
        <cylinder radius="0.015" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="bh_j12_joint" type="revolute">
    <parent link="bh_finger_11"/>
    <child link="bh_finger_12"/>
    <origin xyz="-0.05 0 0.0339" rpy="1.5708 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="2.44" effort="30" velocity="2"/>
  </joint>
  <!-- finger 1: proximal link -->
  <link name="bh_finger_12">
    <inertial>
      <origin xyz="-0.030745 0.0019837 0.00068129" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.3832e-06" ixy="2.5967e-06" ixz="-2.9222e-07" iyy="5.9343e-05" iyz="2.4133e-09" izz="6.0411e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_12_1">
      <origin xyz="-0.035 0.002 0" rpy="0 1.5707963267949 0"/>
      <geometry>
        <cylinder radius="0.0105" length="0.049"/>
      </geometry>
    </collision>
  </link>
  <!-- distal joint coupled to the proximal joint -->
  <joint name="bh_j13_joint" type="revolute">
    <parent link="bh_finger_12"/>
    <child link="bh_finger_13"/>
    <origin xyz="-0.069936 0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.84" effort="30" velocity="2"/>
    <mimic joint="bh_j12_joint" multiplier="0.344262295081967" offset="0"/>
  </joint>
  <!-- finger 1: distal link (fingertip) -->
  <link name="bh_finger_13">
    <inertial>
      <origin xyz="-0.016427 0.015348 0.00063234" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.9434e-05" ixy="1.4715e-05" ixz="-1.3785e-09" iyy="2.2457e-05" iyz="9.4538e-10" izz="3.4232e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_13_1">
      <origin xyz="-0.0182070482241962 0.016393699855792 0" rpy="0 1.5707963267949 2.40855436775217"/>
      <geometry>
        <cylinder radius="0.009" length="0.033"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== finger 2 ===== -->
  <!-- spread of finger 2 mirrors finger 1 (opposite axis, same joint value) -->
  <joint name="bh_j21_joint" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_finger_21"/>
    <origin xyz="-0.025 0 0.0415" rpy="0 0 -1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.1416" effort="30" velocity="2"/>
    <mimic joint="bh_j11_joint" multiplier="1" offset="0"/>
  </joint>
  <!-- finger 2: spread knuckle -->
  <link name="bh_finger_21">
    <inertial>
      <origin xyz="-0.033751 0 0.018292" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.9875e-05" ixy="0" ixz="9.8185e-06" iyy="6.0239e-05" iyz="0" izz="5.0781e-05"/>
    </inertial>
    <collision name="bh_finger_21_box_1">
      <origin xyz="-0.0275 0 0.01225" rpy="0 0 1.57079632679"/>
      <geometry>
        <box size="0.025 0.075 0.0245"/>
      </geometry>
    </collision>
    <collision name="bh_finger_21_cylinder_1">
      <origin xyz="-0.05 0 0.034" rpy="0 1.5707963267949 1.57079632679"/>
      <geometry>
        <cylinder radius="0.015" length="0.025"/>
      </geometry>
    </collision>
  </link>
  <joint name="bh_j22_joint" type="revolute">
    <parent link="bh_finger_21"/>
    <child link="bh_finger_22"/>
    <origin xyz="-0.05 0 0.0339" rpy="1.5708 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="2.44" effort="30" velocity="2"/>
  </joint>
  <!-- finger 2: proximal link -->
  <link name="bh_finger_22">
    <inertial>
      <origin xyz="-0.030745 0.0019837 0.00068129" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.3832e-06" ixy="2.5967e-06" ixz="-2.9222e-07" iyy="5.9343e-05" iyz="2.4133e-09" izz="6.0411e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_22_1">
      <origin xyz="-0.035 0.002 0" rpy="0 1.5707963267949 0"/>
      <geometry>
        <cylinder radius="0.0105" length="0.049"/>
      </geometry>
    </collision>
  </link>
  <!-- distal joint coupled to the proximal joint -->
  <joint name="bh_j23_joint" type="revolute">
    <parent link="bh_finger_22"/>
    <child link="bh_finger_23"/>
    <origin xyz="-0.069936 0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.84" effort="30" velocity="2"/>
    <mimic joint="bh_j22_joint" multiplier="0.344262295081967" offset="0"/>
  </joint>
  <!-- finger 2: distal link (fingertip) -->
  <link name="bh_finger_23">
    <inertial>
      <origin xyz="-0.016427 0.015348 0.00063234" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.9434e-05" ixy="1.4715e-05" ixz="-1.3785e-09" iyy="2.2457e-05" iyz="9.4538e-10" izz="3.4232e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_23_1">
      <origin xyz="-0.0182070482241962 0.016393699855792 0" rpy="0 1.5707963267949 2.40855436775217"/>
      <geometry>
        <cylinder radius="0.009" length="0.033"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== finger 3 (fixed base, no spread joint) ===== -->
  <joint name="bh_j32_joint" type="revolute">
    <parent link="bh_palm"/>
    <child link="bh_finger_32"/>
    <origin xyz="0 -0.05 0.0754" rpy="1.5708 0 1.5708"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="2.44" effort="30" velocity="2"/>
  </joint>
  <!-- finger 3: proximal link -->
  <link name="bh_finger_32">
    <inertial>
      <origin xyz="-0.030745 0.0019837 0.00068129" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.3832e-06" ixy="2.5967e-06" ixz="-2.9222e-07" iyy="5.9343e-05" iyz="2.4133e-09" izz="6.0411e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_32_1">
      <origin xyz="-0.035 0.002 0" rpy="0 1.5707963267949 0"/>
      <geometry>
        <cylinder radius="0.0105" length="0.049"/>
      </geometry>
    </collision>
  </link>
  <!-- distal joint coupled to the proximal joint -->
  <joint name="bh_j33_joint" type="revolute">
    <parent link="bh_finger_32"/>
    <child link="bh_finger_33"/>
    <origin xyz="-0.069936 0.003 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.84" effort="30" velocity="2"/>
    <mimic joint="bh_j32_joint" multiplier="0.344262295081967" offset="0"/>
  </joint>
  <!-- finger 3: distal link (fingertip) -->
  <link name="bh_finger_33">
    <inertial>
      <origin xyz="-0.016427 0.015348 0.00063234" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.9434e-05" ixy="1.4715e-05" ixz="-1.3785e-09" iyy="2.2457e-05" iyz="9.4538e-10" izz="3.4232e-05"/>
    </inertial>
    <collision name="capsule_bh_finger_33_1">
      <origin xyz="-0.0182070482241962 0.016393699855792 0" rpy="0 1.5707963267949 2.40855436775217"/>
      <geometry>
        <cylinder radius="0.009" length="0.033"/>
      </geometry>
    </collision>
  </link>
</robot>
