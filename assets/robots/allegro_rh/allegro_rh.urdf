<?xml version="1.0"?>
<!--
  allegro_rh: Wonik Allegro right hand (16 revolute joints), for the frogger grasp server.

  Kinematic and inertial facts (link frames, joint axes and limits, masses, inertias, primitive
  collision shapes) follow the FRoGGeR authors' simplified Allegro model; this file is our own
  rewrite of those facts in URDF. Every link frame, and every link and joint name, is identical to
  that model, so fingertip contact points and geometry carry over unchanged.

  Units: m, rad, kg, kg m^2, N m, rad/s. A floating base is declared in allegro_rh.hand.json (URDF
  floating joints are not used). Fingers flex toward the palm's +x side; fingertips are spheres
  of radius 0.012 m. Joint axes keep the reference's 6-digit rounding (hence the tiny components).
  Velocity limits are not in the reference: 7 rad/s is our assumption. No visual meshes.
  Collision names starting with "capsule" would denote capsules (none in this hand).
-->
<robot name="allegro_rh">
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
