<?xml version="1.0"?>
<!-- Underactuated finger: the distal joint follows the proximal one (Barrett style). -->
<robot name="mimic">
  <link name="palm">
    <collision><geometry><box size="0.05 0.05 0.02"/></geometry></collision>
  </link>
  <joint name="proximal" type="revolute">
    <parent link="palm"/>
    <child link="phalanx"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.4" effort="1" velocity="2"/>
  </joint>
  <link name="phalanx">
    <collision name="capsule_phalanx">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="distal" type="revolute">
    <parent link="phalanx"/>
    <child link="fingertip"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <mimic joint="proximal" multiplier="0.3442622950819672" offset="0.1"/>
    <limit lower="0" upper="0.94" effort="1" velocity="2"/>
  </joint>
  <link name="fingertip">
    <collision name="tip"><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
</robot>
