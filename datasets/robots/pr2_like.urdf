<?xml version="1.0"?>
<!-- octoclear's PR2-like mobile manipulator: holonomic base (placed by the scene's Pose2D),
     torso lift, one 7-DOF arm (the PR2's right arm), a parallel-jaw gripper and a pan/tilt head
     with the depth camera. Collision geometry is primitives only.
     PR2 facts used (Willow Garage PR2 description, pr2_description URDF and the PR2 manual):
       base footprint 0.668 m square; torso lift joint 0.739675 m above the floor, 0.05 m behind
       the base centre, travel 0 .. 0.33 m; shoulder pan 0.188 m to the side of the torso;
       shoulder pan -> lift 0.1 m; upper arm 0.4 m; forearm 0.321 m; wrist -> tool frame 0.18 m;
       right-arm limits: pan -2.2854 .. 0.714602, lift -0.5236 .. 1.3963,
       upper-arm roll -3.9 .. 0.8, elbow flex -2.3213 .. 0, wrist flex -2.18 .. 0,
       forearm and wrist roll continuous; gripper opening up to about 0.09 m;
       head pan +-3.007 (here +-2.857), head tilt -0.4712 .. 1.3963.
     Camera: octoclear's synthetic camera sits 1.55 m above the floor and 0.05 m forward of the
     base centre; the head is mounted so that head_camera_link is exactly there at torso 0 for
     any pan/tilt (both axes pass through it). -->
<robot name="pr2_like">
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <collision><origin xyz="0 0 0.125" rpy="0 0 0"/><geometry><box size="0.668 0.668 0.30"/></geometry></collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/><child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.688675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.33" effort="10000" velocity="0.013"/>
  </joint>
  <link name="torso_lift_link">
    <collision><origin xyz="-0.05 0 -0.25" rpy="0 0 0"/><geometry><box size="0.30 0.30 0.80"/></geometry></collision>
  </link>

  <!-- head -->
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="head_pan_link"/>
    <origin xyz="0.10 0 0.700325" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.857" upper="2.857" effort="6" velocity="6"/>
  </joint>
  <link name="head_pan_link">
    <collision><origin xyz="-0.12 0 0.02" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.12"/></geometry></collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/><child link="head_tilt_link"/>
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.4712" upper="1.3963" effort="5" velocity="5"/>
  </joint>
  <link name="head_tilt_link">
    <collision><origin xyz="-0.04 0 0" rpy="0 0 0"/><geometry><box size="0.10 0.24 0.08"/></geometry></collision>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="head_tilt_link"/><child link="head_camera_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="head_camera_link"/>
  <!-- optical frame: z forward, x right, y down -->
  <joint name="head_camera_optical_joint" type="fixed">
    <parent link="head_camera_link"/><child link="head_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="head_camera_optical_frame"/>

  <!-- right arm -->
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/><child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2854" upper="0.714602" effort="30" velocity="2.088"/>
  </joint>
  <link name="r_shoulder_pan_link">
    <collision><origin xyz="0 0 -0.10" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.25"/></geometry></collision>
  </link>
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/><child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
  </joint>
  <link name="r_shoulder_lift_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/><child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
  </joint>
  <link name="r_upper_arm_link">
    <collision><origin xyz="0.22 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.055" length="0.30"/></geometry></collision>
  </link>
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/><child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0.0" effort="30" velocity="3.3"/>
  </joint>
  <link name="r_elbow_flex_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.055"/></geometry></collision>
  </link>
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/><child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
  </joint>
  <link name="r_forearm_link">
    <collision><origin xyz="0.17 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.045" length="0.22"/></geometry></collision>
  </link>
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/><child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0.0" effort="10" velocity="3.078"/>
  </joint>
  <link name="r_wrist_flex_link">
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/><child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
  </joint>
  <link name="r_wrist_roll_link"/>
  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/><child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_palm_link">
    <collision><origin xyz="0.075 0 0" rpy="0 0 0"/><geometry><box size="0.08 0.11 0.05"/></geometry></collision>
  </link>
  <!-- fingers: prismatic along the palm's y, value = half the opening (0 .. 0.045 m) -->
  <joint name="r_gripper_l_finger_joint" type="prismatic">
    <parent link="r_gripper_palm_link"/><child link="r_gripper_l_finger_link"/>
    <origin xyz="0.115 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.045" effort="100" velocity="0.2"/>
  </joint>
  <link name="r_gripper_l_finger_link">
    <collision><origin xyz="0.0375 0.006 0" rpy="0 0 0"/><geometry><box size="0.075 0.012 0.024"/></geometry></collision>
  </link>
  <joint name="r_gripper_r_finger_joint" type="prismatic">
    <parent link="r_gripper_palm_link"/><child link="r_gripper_r_finger_link"/>
    <origin xyz="0.115 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.045" effort="100" velocity="0.2"/>
  </joint>
  <link name="r_gripper_r_finger_link">
    <collision><origin xyz="0.0375 -0.006 0" rpy="0 0 0"/><geometry><box size="0.075 0.012 0.024"/></geometry></collision>
  </link>
</robot>
