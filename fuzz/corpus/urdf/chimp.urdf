<?xml version="1.0"?>
<!--
  A CHIMP-like mobile manipulator for jig (CMU CHIMP at the DARPA Robotics
  Challenge; the arm follows a KUKA iiwa-like 7-joint layout). Written for this
  project; not a model of the real robot's dimensions.

  Frames at q = 0: x forward, y left, z up; the arm points straight up from the
  front of the torso (arm_joint_2 = +90 deg brings it level, pointing forward).
  - base_link: on the ground, centre of the chassis (0.8 x 0.6 x 0.4 m).
  - torso_link: column to 1.0 m; the arm mount bracket in front (x = 0.25 m).
  - arm_joint_1 at 1.0 m, shoulder (arm_joint_2) at 1.1 m; shoulder-elbow 0.45 m,
    elbow-wrist 0.42 m, wrist-flange 0.10 m, flange-tool 0.12 m.
  - arm_link_7 is the flange; gripper_base sits on its face (z + 0.02 m).
  - Fingers: prismatic, 0 (closed, touching at the middle) to 0.05 m each (0.1 m
    opening), left along gripper_base +y, right along -y.
  - gripper_tcp: the tool frame used by grasp TSRs: origin between the finger
    pads (0.10 m beyond the palm), z = approach (out of the palm, towards the
    fingertips), y = along a grasped cylinder's axis (perpendicular to the finger
    motion), x = the finger closing line (y cross z).

  Collision geometry: primitives only. <disable_collisions> is a jig extension
  (urdfdom ignores it) for pairs that overlap by design.
-->
<robot name="chimp">
  <!-- Mobile base: root link, on the ground. -->
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <geometry><box size="0.8 0.6 0.4"/></geometry>
    </collision>
  </link>
  <!-- Torso column (to 1.0 m) and the arm mount bracket. -->
  <link name="torso_link">
    <collision>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><cylinder radius="0.15" length="0.6"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.19 0 0.45" rpy="0 0 0"/>
      <geometry><box size="0.12 0.14 0.1"/></geometry>
    </collision>
  </link>
  <link name="arm_link_0">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="arm_link_1">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>
  <link name="arm_link_2">
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="arm_link_3">
    <collision>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <link name="arm_link_4">
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="arm_link_5">
    <collision>
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="arm_link_6">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="arm_link_7">
    <collision>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.02"/></geometry>
    </collision>
  </link>
  <!-- Parallel gripper: palm, two fingers, tool frame. -->
  <link name="gripper_base">
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.14 0.06"/></geometry>
    </collision>
  </link>
  <link name="gripper_finger_left">
    <collision>
      <origin xyz="0 0.005 0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.08"/></geometry>
    </collision>
  </link>
  <link name="gripper_finger_right">
    <collision>
      <origin xyz="0 -0.005 0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.08"/></geometry>
    </collision>
  </link>
  <link name="gripper_tcp"/>

  <joint name="torso_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso_link"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
  </joint>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="torso_link"/>
    <child link="arm_link_0"/>
    <origin xyz="0.25 0 0.5" rpy="0 0 0"/>
  </joint>
  <joint name="arm_joint_1" type="revolute">
    <parent link="arm_link_0"/>
    <child link="arm_link_1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="1.48" effort="320"/>
  </joint>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.48" effort="320"/>
  </joint>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="1.75" effort="176"/>
  </joint>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" velocity="1.31" effort="176"/>
  </joint>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" velocity="2.27" effort="110"/>
  </joint>
  <joint name="arm_joint_6" type="revolute">
    <parent link="arm_link_5"/>
    <child link="arm_link_6"/>
    <origin xyz="0 0 0.22" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0944" upper="2.0944" velocity="2.36" effort="40"/>
  </joint>
  <joint name="arm_joint_7" type="revolute">
    <parent link="arm_link_6"/>
    <child link="arm_link_7"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0543" upper="3.0543" velocity="2.36" effort="40"/>
  </joint>
  <joint name="gripper_base_joint" type="fixed">
    <parent link="arm_link_7"/>
    <child link="gripper_base"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="gripper_finger_left_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="gripper_finger_left"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="100"/>
  </joint>
  <joint name="gripper_finger_right_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="gripper_finger_right"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" velocity="0.1" effort="100"/>
  </joint>
  <joint name="gripper_tcp_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="gripper_tcp"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
  </joint>

  <!-- The fingers touch when closed (q = 0). -->
  <disable_collisions link1="gripper_finger_left" link2="gripper_finger_right"/>
</robot>
