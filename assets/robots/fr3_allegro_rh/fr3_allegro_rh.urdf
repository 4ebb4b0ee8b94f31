<?xml version="1.0"?>
<!--
  fr3_allegro_rh: Franka Research 3 arm (7 revolute joints) carrying a Wonik Allegro right hand
  (16 revolute joints), for the frogger grasp server. 23 degrees of freedom.

  Facts (link frames, joint axes, limits, masses, inertias, primitive collision shapes) follow the
  FRoGGeR authors' fr3_algr_rh model, rewritten here as our own URDF. Link and joint names and
  every link frame are identical to that model; the hand part is identical to allegro_rh.urdf.
  As in the reference, the fr3_link6 frame is turned +90 deg about its joint axis relative to
  Franka's original description, and the palm is welded 0.12 m above the fr3_link7 flange, turned
  -45 deg about the flange axis.

  Base: fixed (declared in fr3_allegro_rh.hand.json): fr3_link0 is the world frame; its origin
  is on the table top, which is the plane z = 0 (the table itself is scene geometry, not part of
  the robot). Units: m, rad, kg, kg m^2, N m, rad/s.

  Capsule encoding: a <collision> whose name starts with "capsule" and whose geometry is a
  <cylinder radius="r" length="L"/> is a capsule: a segment of length L along the collision
  frame's z axis, centred at its origin, swept by a sphere of radius r (total length L + 2r).
  Other cylinders are plain cylinders. Arm joint friction (N m) and damping (N m s/rad) are
  identification results quoted by the reference. Allegro velocity limits (7 rad/s) are our
  assumption; the reference gives none. No visual meshes.
-->
<robot name="fr3_allegro_rh">
  <!-- arm: base, standing on the table -->
  <link name="fr3_link0">
    <inertial>
      <origin xyz="-0.03762 0 0.061412" rpy="0 0 0"/>
      <mass value="0.62977"/>
      <inertia ixx="0.0019855" ixy="0" ixz="-0.0001985" iyy="0.0034589" iyz="0" izz="0.0036964"/>
    </inertial>
    <collision name="fr3_link0_box_1">
      <origin xyz="-0.043 0 0.05" rpy="0 0 0"/>
      <geometry>
        <box size="0.23 0.15 0.1"/>
      </geometry>
    </collision>
    <collision name="fr3_link0_box_2">
      <origin xyz="-0.01 0 0.12" rpy="0 0 0"/>
      <geometry>
        <box size="0.14 0.12 0.04"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint1" type="revolute">
    <parent link="fr3_link0"/>
    <child link="fr3_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.3093" upper="2.3093" effort="87" velocity="2"/>
    <dynamics damping="0.0628" friction="0.2549"/>
  </joint>
  <!-- arm: shoulder -->
  <link name="fr3_link1">
    <inertial>
      <origin xyz="0 -0.016667 -0.05" rpy="0 0 0"/>
      <mass value="4.9707"/>
      <inertia ixx="0.040696" ixy="0" ixz="0" iyy="0.027895" iyz="0.0014881" izz="0.021218"/>
    </inertial>
    <collision name="capsule_fr3_link1_1">
      <origin xyz="0 -0.05 -0.05" rpy="0.52359877559 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.1"/>
      </geometry>
    </collision>
    <collision name="fr3_link1_cylinder_1">
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.12"/>
      </geometry>
    </collision>
    <collision name="capsule_fr3_link1_2">
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.16"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint2" type="revolute">
    <parent link="fr3_link1"/>
    <child link="fr3_link2"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5133" upper="1.5133" effort="87" velocity="1"/>
    <dynamics damping="0.2088" friction="0.1413"/>
  </joint>
  <!-- arm: upper arm -->
  <link name="fr3_link2">
    <inertial>
      <origin xyz="0 -0.12064 0.025641" rpy="0 0 0"/>
      <mass value="0.64693"/>
      <inertia ixx="0.0065165" ixy="0" ixz="0" iyy="0.0016969" iyz="-0.0015597" izz="0.0058885"/>
    </inertial>
    <collision name="capsule_fr3_link2_1">
      <origin xyz="0 -0.195 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.11"/>
      </geometry>
    </collision>
    <collision name="capsule_fr3_link2_2">
      <origin xyz="0 -0.05 0.05" rpy="-1.0471975512 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.12"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint3" type="revolute">
    <parent link="fr3_link2"/>
    <child link="fr3_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.4937" upper="2.4937" effort="87" velocity="1.5"/>
    <dynamics damping="0.0361" friction="0.1879"/>
  </joint>
  <!-- arm: elbow -->
  <link name="fr3_link3">
    <inertial>
      <origin xyz="0.072143 0.01 -0.0085714" rpy="0 0 0"/>
      <mass value="3.2286"/>
      <inertia ixx="0.012774" ixy="0.0010378" ixz="-0.00088951" iyy="0.0070746" iyz="0.00069184" izz="0.013515"/>
    </inertial>
    <collision name="fr3_link3_sphere_1">
      <origin xyz="0.04 0.035 -0.03" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.06"/>
      </geometry>
    </collision>
    <collision name="capsule_fr3_link3_1">
      <origin xyz="0.085 0 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.12"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint4" type="revolute">
    <parent link="fr3_link3"/>
    <child link="fr3_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7478" upper="-0.4461" effort="87" velocity="1.25"/>
    <dynamics damping="0.2174" friction="0.3625"/>
  </joint>
  <!-- arm: forearm -->
  <link name="fr3_link4">
    <inertial>
      <origin xyz="-0.08 0.11 0" rpy="0 0 0"/>
      <mass value="3.5879"/>
      <inertia ixx="0.013326" ixy="0" ixz="0" iyy="0.0058841" iyz="3.6439e-14" izz="0.013326"/>
    </inertial>
    <collision name="capsule_fr3_link4_1">
      <origin xyz="-0.08 0.11 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.06" length="0.1"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint5" type="revolute">
    <parent link="fr3_link4"/>
    <child link="fr3_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.48" upper="2.48" effort="12" velocity="3"/>
    <dynamics damping="0.1021" friction="0.2728"/>
  </joint>
  <!-- arm: forearm / wrist -->
  <link name="fr3_link5">
    <inertial>
      <origin xyz="0 0.054052 -0.031226" rpy="0 0 0"/>
      <mass value="1.2259"/>
      <inertia ixx="0.0073008" ixy="0" ixz="0" iyy="0.005003" iyz="0.00097758" izz="0.0035848"/>
    </inertial>
    <collision name="fr3_link5_box_1">
      <origin xyz="0 0.085 -0.1" rpy="-0.174533 0 0"/>
      <geometry>
        <box size="0.07 0.045 0.2"/>
      </geometry>
    </collision>
    <collision name="capsule_fr3_link5_1">
      <origin xyz="0 0.04 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.05" length="0.11"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint6" type="revolute">
    <parent link="fr3_link5"/>
    <child link="fr3_link6"/>
    <origin xyz="0 0 0" rpy="0 -1.5707963267949 1.5707963267949"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8521" upper="4.2094" effort="12" velocity="1.5"/>
    <dynamics damping="0.00016128" friction="0.1529"/>
  </joint>
  <!-- arm: wrist -->
  <link name="fr3_link6">
    <inertial>
      <origin xyz="0.063231 -0.0021948 0.0078052" rpy="0 0 0"/>
      <mass value="1.6666"/>
      <inertia ixx="0.00454" ixy="0.00043226" ixz="0.00043226" iyy="0.0034907" iyz="-0.00015863" izz="0.0055593"/>
    </inertial>
    <collision name="fr3_link6_sphere_1">
      <origin xyz="0.03 0.01 0.02" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.06"/>
      </geometry>
    </collision>
    <collision name="capsule_fr3_link6_1">
      <origin xyz="0.0845 -0.01 0" rpy="1.57079632679 0 0"/>
      <geometry>
        <cylinder radius="0.051" length="0.105"/>
      </geometry>
    </collision>
  </link>
  <joint name="fr3_joint7" type="revolute">
    <parent link="fr3_link6"/>
    <child link="fr3_link7"/>
    <origin xyz="0.0879999999999999 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6895" upper="2.6895" effort="12" velocity="3"/>
    <dynamics damping="0.0632" friction="0.2097"/>
  </joint>
  <!-- arm: flange -->
  <link name="fr3_link7">
    <inertial>
      <origin xyz="0.012874 0.01264 0.08083" rpy="0 0 0"/>
      <mass value="0.73552"/>
      <inertia ixx="0.00066482" ixy="-0.00020314" ixz="-1.4906e-05" iyy="0.00066981" iyz="-1.5135e-05" izz="0.0010836"/>
    </inertial>
    <collision name="fr3_link7_box_1">
      <origin xyz="0.0275 0.027 0.087" rpy="0 0 -0.78539816339"/>
      <geometry>
        <box size="0.07 0.1 0.02"/>
      </geometry>
    </collision>
    <collision name="fr3_link7_cylinder_1">
      <origin xyz="0 0 0.082" rpy="0 0 -0.78539816339"/>
      <geometry>
        <cylinder radius="0.045" length="0.05"/>
      </geometry>
    </collision>
    <collision name="fr3_link7_box_2">
      <origin xyz="0.0275 0.027 0.072" rpy="0.3 0 -0.78539816339"/>
      <geometry>
        <box size="0.07 0.1 0.02"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== hand mount ===== -->
  <joint name="arm_hand_weld" type="fixed">
    <parent link="fr3_link7"/>
    <child link="algr_rh_palm"/>
    <origin xyz="0 0 0.12" rpy="0 0 -0.785398163397448"/>
  </joint>
  <!-- palm; frame at the wrist mount, +z toward the fingers, +x out of the palm face -->
  <link name="algr_rh_palm">
    <inertial>
      <origin xyz="-0.0093 0 0.0475" rpy="0 0 0"/>
      <mass value="0.4154"/>
      <inertia ixx="0.00075444" ixy="0" ixz="0" iyy="0.00037004" iyz="0" izz="0.00049964"/>
    </inertial>
    <collision name="algr_rh_palm_box_1">
      <origin xyz="-0.0093 0 0.0475" rpy="0 0 0"/>
      <geometry>
        <box size="0.0408 0.113 0.095"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== index finger ===== -->
  <joint name="algr_rh_if_axl" type="revolute">
    <parent link="algr_rh_palm"/>
    <child link="algr_rh_if_bs"/>
    <origin xyz="0 0.0435 0.093458" rpy="-0.087267 0 0"/>
    <axis xyz="0 -3.07439977018098e-07 0.999999999999953"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- index finger: base (axial) link -->
  <link name="algr_rh_if_bs">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.0167e-06" ixy="0" ixz="0" iyy="6.4768e-07" iyz="0" izz="1.1309e-06"/>
    </inertial>
    <collision name="algr_rh_if_bs_box_1">
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0164"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_if_mcp" type="revolute">
    <parent link="algr_rh_if_bs"/>
    <child link="algr_rh_if_px"/>
    <origin xyz="0 -3.97115004054094e-07 0.0164003745335983" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 3.07439977018098e-07"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- index finger: proximal phalanx -->
  <link name="algr_rh_if_px">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.9891e-05" ixy="0" ixz="0" iyy="1.7876e-05" iyz="0" izz="6.1772e-06"/>
    </inertial>
    <collision name="algr_rh_if_px_box_1">
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.054"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_if_pip" type="revolute">
    <parent link="algr_rh_if_px"/>
    <child link="algr_rh_if_md"/>
    <origin xyz="0 6.0339918239033e-07 0.0539995396705927" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 3.07439977018098e-07"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- index finger: middle phalanx -->
  <link name="algr_rh_if_md">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.5995e-06" ixy="0" ixz="0" iyy="5.4987e-06" iyz="0" izz="3.3737e-06"/>
    </inertial>
    <collision name="algr_rh_if_md_box_1">
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0384"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_if_dip" type="revolute">
    <parent link="algr_rh_if_md"/>
    <child link="algr_rh_if_ds"/>
    <origin xyz="0 1.87235196826008e-07 0.0384001422518842" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 3.07439977018098e-07"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- index finger: distal phalanx with the fingertip sphere -->
  <link name="algr_rh_if_ds">
    <inertial>
      <origin xyz="0 0 0.011823" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="4.7816e-06" ixy="0" ixz="0" iyy="4.4476e-06" iyz="0" izz="2.0646e-06"/>
    </inertial>
    <collision name="algr_rh_if_ds_box_1">
      <origin xyz="0 0 0.00235" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0247"/>
      </geometry>
    </collision>
    <collision name="algr_rh_if_ds_sphere_1">
      <origin xyz="0 0 0.0267" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.012"/>
      </geometry>
    </collision>
    <collision name="algr_rh_if_ds_cylinder_1">
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.012" length="0.0267"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== middle finger ===== -->
  <joint name="algr_rh_mf_axl" type="revolute">
    <parent link="algr_rh_palm"/>
    <child link="algr_rh_mf_bs"/>
    <origin xyz="0 0 0.0957" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- middle finger: base (axial) link -->
  <link name="algr_rh_mf_bs">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.0167e-06" ixy="0" ixz="0" iyy="6.4768e-07" iyz="0" izz="1.1309e-06"/>
    </inertial>
    <collision name="algr_rh_mf_bs_box_1">
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0164"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_mf_mcp" type="revolute">
    <parent link="algr_rh_mf_bs"/>
    <child link="algr_rh_mf_px"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- middle finger: proximal phalanx -->
  <link name="algr_rh_mf_px">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.9891e-05" ixy="0" ixz="0" iyy="1.7876e-05" iyz="0" izz="6.1772e-06"/>
    </inertial>
    <collision name="algr_rh_mf_px_box_1">
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.054"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_mf_pip" type="revolute">
    <parent link="algr_rh_mf_px"/>
    <child link="algr_rh_mf_md"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- middle finger: middle phalanx -->
  <link name="algr_rh_mf_md">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.5995e-06" ixy="0" ixz="0" iyy="5.4987e-06" iyz="0" izz="3.3737e-06"/>
    </inertial>
    <collision name="algr_rh_mf_md_box_1">
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0384"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_mf_dip" type="revolute">
    <parent link="algr_rh_mf_md"/>
    <child link="algr_rh_mf_ds"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- middle finger: distal phalanx with the fingertip sphere -->
  <link name="algr_rh_mf_ds">
    <inertial>
      <origin xyz="0 0 0.011823" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="4.7816e-06" ixy="0" ixz="0" iyy="4.4476e-06" iyz="0" izz="2.0646e-06"/>
    </inertial>
    <collision name="algr_rh_mf_ds_box_1">
      <origin xyz="0 0 0.00235" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0247"/>
      </geometry>
    </collision>
    <collision name="algr_rh_mf_ds_sphere_1">
      <origin xyz="0 0 0.0267" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.012"/>
      </geometry>
    </collision>
    <collision name="algr_rh_mf_ds_cylinder_1">
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.012" length="0.0267"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== ring finger ===== -->
  <joint name="algr_rh_rf_axl" type="revolute">
    <parent link="algr_rh_palm"/>
    <child link="algr_rh_rf_bs"/>
    <origin xyz="0 -0.0435 0.093458" rpy="0.087267 0 0"/>
    <axis xyz="0 3.07439977018098e-07 0.999999999999953"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- ring finger: base (axial) link -->
  <link name="algr_rh_rf_bs">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.0167e-06" ixy="0" ixz="0" iyy="6.4768e-07" iyz="0" izz="1.1309e-06"/>
    </inertial>
    <collision name="algr_rh_rf_bs_box_1">
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0164"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_rf_mcp" type="revolute">
    <parent link="algr_rh_rf_bs"/>
    <child link="algr_rh_rf_px"/>
    <origin xyz="0 3.97115004054094e-07 0.0164003745335983" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 -3.07439977018098e-07"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- ring finger: proximal phalanx -->
  <link name="algr_rh_rf_px">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.9891e-05" ixy="0" ixz="0" iyy="1.7876e-05" iyz="0" izz="6.1772e-06"/>
    </inertial>
    <collision name="algr_rh_rf_px_box_1">
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.054"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_rf_pip" type="revolute">
    <parent link="algr_rh_rf_px"/>
    <child link="algr_rh_rf_md"/>
    <origin xyz="0 -6.0339918239033e-07 0.0539995396705927" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 -3.07439977018098e-07"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- ring finger: middle phalanx -->
  <link name="algr_rh_rf_md">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.5995e-06" ixy="0" ixz="0" iyy="5.4987e-06" iyz="0" izz="3.3737e-06"/>
    </inertial>
    <collision name="algr_rh_rf_md_box_1">
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0384"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_rf_dip" type="revolute">
    <parent link="algr_rh_rf_md"/>
    <child link="algr_rh_rf_ds"/>
    <origin xyz="0 -1.87235196826008e-07 0.0384001422518842" rpy="0 0 0"/>
    <axis xyz="0 0.999999999999953 -3.07439977018098e-07"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- ring finger: distal phalanx with the fingertip sphere -->
  <link name="algr_rh_rf_ds">
    <inertial>
      <origin xyz="0 0 0.011823" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="4.7816e-06" ixy="0" ixz="0" iyy="4.4476e-06" iyz="0" izz="2.0646e-06"/>
    </inertial>
    <collision name="algr_rh_rf_ds_box_1">
      <origin xyz="0 0 0.00235" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0247"/>
      </geometry>
    </collision>
    <collision name="algr_rh_rf_ds_sphere_1">
      <origin xyz="0 0 0.0267" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.012"/>
      </geometry>
    </collision>
    <collision name="algr_rh_rf_ds_cylinder_1">
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.012" length="0.0267"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== thumb ===== -->
  <joint name="algr_rh_th_cmc" type="revolute">
    <parent link="algr_rh_palm"/>
    <child link="algr_rh_th_mp"/>
    <origin xyz="-0.0182 0.019333 0.049013" rpy="3.14159 -1.48353 1.5708"/>
    <axis xyz="-0.999999999999882 -3.20140789933537e-07 -3.65765390156203e-07"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- thumb: metacarpal (in the palm) -->
  <link name="algr_rh_th_mp">
    <inertial>
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <mass value="0.0176"/>
      <inertia ixx="4.7318e-06" ixy="0" ixz="0" iyy="4.9161e-06" iyz="0" izz="3.5752e-06"/>
    </inertial>
    <collision name="algr_rh_th_mp_box_1">
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <geometry>
        <box size="0.0358 0.034 0.0455"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_th_axl" type="revolute">
    <parent link="algr_rh_th_mp"/>
    <child link="algr_rh_th_bs"/>
    <origin xyz="-0.0270002319738319 0.00500003148112932 0.0399000477261241" rpy="0 0 0"/>
    <axis xyz="-3.65765712134758e-07 1.00563758198993e-06 0.999999999999427"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- thumb: base (axial) link -->
  <link name="algr_rh_th_bs">
    <inertial>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.0606e-06" ixy="0" ixz="0" iyy="6.9164e-07" iyz="0" izz="1.1309e-06"/>
    </inertial>
    <collision name="algr_rh_th_bs_box_1">
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0177"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_th_mcp" type="revolute">
    <parent link="algr_rh_th_bs"/>
    <child link="algr_rh_th_px"/>
    <origin xyz="6.82583616205823e-07 1.78003027265922e-08 0.0177002952668525" rpy="0 0 0"/>
    <axis xyz="-3.20140422105932e-07 0.999999999999443 -1.00563769908633e-06"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- thumb: proximal phalanx -->
  <link name="algr_rh_th_px">
    <inertial>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <mass value="0.038"/>
      <inertia ixx="1.0761e-05" ixy="0" ixz="0" iyy="9.5827e-06" iyz="0" izz="3.6113e-06"/>
    </inertial>
    <collision name="algr_rh_th_px_box_1">
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0514"/>
      </geometry>
    </collision>
  </link>
  <joint name="algr_rh_th_ipl" type="revolute">
    <parent link="algr_rh_th_px"/>
    <child link="algr_rh_th_ds"/>
    <origin xyz="-2.36576144955342e-07 5.16893108523653e-08 0.0513996110485416" rpy="0 0 0"/>
    <axis xyz="-3.20140422105932e-07 0.999999999999443 -1.00563769908633e-06"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="7"/>
    <dynamics damping="0.015"/>
  </joint>
  <!-- thumb: distal phalanx with the fingertip sphere -->
  <link name="algr_rh_th_ds">
    <inertial>
      <origin xyz="0 0 0.019365" rpy="0 0 0"/>
      <mass value="0.0556"/>
      <inertia ixx="1.6162e-05" ixy="0" ixz="0" iyy="1.5383e-05" iyz="0" izz="4.4611e-06"/>
    </inertial>
    <collision name="algr_rh_th_ds_box_1">
      <origin xyz="0 0 0.01015" rpy="0 0 0"/>
      <geometry>
        <box size="0.0196 0.0275 0.0403"/>
      </geometry>
    </collision>
    <collision name="algr_rh_th_ds_sphere_1">
      <origin xyz="0 0 0.0423" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.012"/>
      </geometry>
    </collision>
    <collision name="algr_rh_th_ds_cylinder_1">
      <origin xyz="0 0 0.02115" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.012" length="0.0423"/>
      </geometry>
    </collision>
  </link>
</robot>
