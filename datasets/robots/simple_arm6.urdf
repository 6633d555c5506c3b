<?xml version="1.0"?>
<!-- A simple 6-DOF arm on a fixed pedestal (for tests): shoulder pan/lift, elbow, three wrist
     joints, a two-finger gripper. Not a real product; round link lengths. -->
<robot name="simple_arm6">
  <link name="world_base">
    <collision><origin xyz="0 0 0.4" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.8"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="world_base"/><child link="l1"/>
    <origin xyz="0 0 0.85" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="1" velocity="1"/>
  </joint>
  <link name="l1"/>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></collision>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <link name="l3">
    <collision><origin xyz="0.18 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.035" length="0.26"/></geometry></collision>
  </link>
  <joint name="j4" type="continuous">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="l4"/>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="1" velocity="1"/>
  </joint>
  <link name="l5"/>
  <joint name="j6" type="continuous">
    <parent link="l5"/><child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="hand">
    <collision><origin xyz="0.05 0 0" rpy="0 0 0"/><geometry><box size="0.06 0.10 0.04"/></geometry></collision>
  </link>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="hand"/><child link="finger_a"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <link name="finger_a">
    <collision><origin xyz="0.03 0.005 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry></collision>
  </link>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="hand"/><child link="finger_b"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <link name="finger_b">
    <collision><origin xyz="0.03 -0.005 0" rpy="0 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry></collision>
  </link>
</robot>
