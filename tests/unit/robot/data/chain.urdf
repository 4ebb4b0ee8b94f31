<?xml version="1.0"?>
<!-- Test robot covering every joint type, every collision shape and a branching tree.
     Child joints of "base" appear in document order: shoulder (revolute) before slider. -->
<robot name="chain">
  <link name="base">
    <collision name="base_box">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.1 0.1"/></geometry>
    </collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0.01 0.02 0.1" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0 1 1"/>
    <limit lower="-1.5" upper="2.0" effort="10" velocity="3"/>
  </joint>
  <link name="upper">
    <collision name="capsule_upper">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0.01 0.2" rpy="0 0.5 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="fore">
    <collision name="fore_cylinder">
      <origin xyz="0 0 0.05" rpy="0.1 0 0"/>
      <geometry><cylinder radius="0.015" length="0.1"/></geometry>
    </collision>
  </link>
  <joint name="wrist_mount" type="fixed">
    <parent link="fore"/>
    <child link="wrist"/>
    <origin xyz="0 0 0.12" rpy="0 0 1.2"/>
  </joint>
  <link name="wrist">
    <collision name="wrist_mesh">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><mesh filename="cube.obj" scale="0.02 0.03 0.04"/></geometry>
    </collision>
  </link>
  <joint name="finger" type="revolute">
    <parent link="wrist"/>
    <child link="tip"/>
    <origin xyz="0.01 0 0.03" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="tip">
    <collision name="tip_sphere">
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="slider" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <origin xyz="-0.05 0 0.1" rpy="0 0 0.7"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.1" upper="0.2" effort="10" velocity="0.5"/>
  </joint>
  <link name="carriage">
    <collision name="carriage_box">
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="carriage"/>
    <child link="sensor"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="sensor">
    <collision name="sensor_sphere">
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
