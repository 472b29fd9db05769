<?xml version="1.0"?>
<robot name="toy">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision>
  </link>
  <link name="arm">
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <link name="hand">
    <collision><origin xyz="0.225 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.02" length="0.45"/></geometry></collision>
  </link>
  <link name="wrist"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="slide"/>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3.1" upper="3.1" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="arm"/><child link="hand"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="10" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="hand"/><child link="wrist"/><origin xyz="0.45 0 0" rpy="0 0 0.5"/><axis xyz="1 0 0"/><limit effort="1" velocity="2"/></joint>
  <joint name="j4" type="prismatic"><parent link="wrist"/><child link="slide"/><axis xyz="0 0 1"/><limit lower="0" upper="0.1" effort="5" velocity="0.2"/></joint>
  <joint name="j5" type="fixed"><parent link="slide"/><child link="tool"/><origin xyz="0 0 0.05"/></joint>
  <disable_collisions link1="base" link2="hand"/>
</robot>
