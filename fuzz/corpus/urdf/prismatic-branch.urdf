<?xml version="1.0"?>
<robot name="seed">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.5"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0 0 0.2" rpy="0 0.3 0"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="1"/>
  </joint>
  <link name="carriage">
    <inertial><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><mass value="1"/><inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
  </link>
  <joint name="left" type="revolute">
    <parent link="carriage"/><child link="left_arm"/>
    <origin xyz="0 0.1 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <link name="left_arm">
    <inertial><origin xyz="0.25 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="right" type="continuous">
    <parent link="carriage"/><child link="right_arm"/>
    <origin xyz="0 -0.1 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_arm">
    <inertial><origin xyz="0 0 0.25"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="tool_fixed" type="fixed">
    <parent link="left_arm"/><child link="tool"/>
    <origin xyz="0.5 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
