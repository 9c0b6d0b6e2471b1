<?xml version="1.0"?>
<!-- The paper's planar arm (Table 4) on its base body, moving in the vertical x-z plane.
     Planar x -> URDF x, planar y (up) -> URDF z; a planar counter-clockwise rotation (about the
     planar z = x × y) is a rotation about URDF -y, hence the joint axes "0 -1 0".
     Parameters and shapes: see README.md beside this file. -->
<robot name="paper_arm">
  <link name="base">
  </link>

  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <link name="link1">
    <!-- 4 kg, l = 1 m, a = b = 0.5 m, I = 0.333 kg m^2 about the in-plane normal (-y) and x;
         axial 0.0098 kg m^2 (a solid cylinder of radius 0.07 m: m r^2 / 2). -->
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.333" ixy="0" ixz="0" iyy="0.333" iyz="0" izz="0.0098"/>
    </inertial>
  </link>

  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>

  <link name="link2">
    <!-- 3 kg, l = 1 m, a = b = 0.5 m, I = 0.25 kg m^2; axial 0.00735 kg m^2 (radius 0.07 m). -->
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.25" ixy="0" ixz="0" iyy="0.25" iyz="0" izz="0.00735"/>
    </inertial>
  </link>

  <!-- The end effector: the tip of link 2, b = 0.5 m beyond its centroid. -->
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
  </joint>

  <link name="tool"/>
</robot>
