<?xml version="1.0"?>
<!-- A test tree for the Pinocchio comparison, not a robot: two branches from the root, a third
     branch inside the left one, unaligned axes, a prismatic joint, a continuous joint, rotated
     and offset inertial frames with products of inertia, fixed links with mass merged into
     moving bodies and into the root, rotated joint origins. -->
<robot name="branched">
  <link name="torso">
    <inertial>
      <origin xyz="0.03 -0.02 0.15" rpy="0.1 0.2 0.3"/>
      <mass value="12"/>
      <inertia ixx="0.40" ixy="0.02" ixz="-0.01" iyy="0.35" iyz="0.015" izz="0.25"/>
    </inertial>
  </link>

  <joint name="c_head_joint" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.45" rpy="0 0 0.7"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.01 0 0.05" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.009"/>
    </inertial>
  </link>

  <joint name="a_left1" type="revolute">
    <parent link="torso"/>
    <child link="l_upper"/>
    <origin xyz="0.1 0.25 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <link name="l_upper">
    <inertial>
      <origin xyz="0.02 0.01 0.2" rpy="0.4 0.1 -0.3"/>
      <mass value="2.2"/>
      <inertia ixx="0.031" ixy="0.001" ixz="-0.002" iyy="0.029" iyz="0.0015" izz="0.006"/>
    </inertial>
  </link>

  <joint name="a_left2" type="prismatic">
    <parent link="l_upper"/>
    <child link="l_slide"/>
    <origin xyz="0 0 0.4" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="200" velocity="0.5"/>
  </joint>
  <link name="l_slide">
    <inertial>
      <origin xyz="0 0.01 0.05" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.0045" iyz="0" izz="0.002"/>
    </inertial>
  </link>

  <joint name="a_left_fixed" type="fixed">
    <parent link="l_slide"/>
    <child link="l_sensor"/>
    <origin xyz="0.05 0 0.1" rpy="0 0.5 0"/>
  </joint>
  <link name="l_sensor">
    <inertial>
      <origin xyz="0.01 0.02 0.03" rpy="0.2 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0.00002" ixz="0" iyy="0.0005" iyz="0" izz="0.0003"/>
    </inertial>
  </link>

  <joint name="a_left3" type="continuous">
    <parent link="l_sensor"/>
    <child link="l_hand"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit effort="10" velocity="5"/>
  </joint>
  <link name="l_hand">
    <inertial>
      <origin xyz="0.03 0 0.04" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0011" ixy="0.0001" ixz="0.00005" iyy="0.0012" iyz="-0.00003" izz="0.0009"/>
    </inertial>
  </link>

  <joint name="a_left_tool" type="fixed">
    <parent link="l_hand"/>
    <child link="l_tool"/>
    <origin xyz="0.06 0 0.1" rpy="0.3 0.2 0.1"/>
  </joint>
  <link name="l_tool"/>

  <joint name="a_left_aux" type="revolute">
    <parent link="l_upper"/>
    <child link="l_aux"/>
    <origin xyz="0 0.05 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="5" velocity="3"/>
  </joint>
  <link name="l_aux">
    <inertial>
      <origin xyz="0 0.06 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <joint name="b_right1" type="revolute">
    <parent link="torso"/>
    <child link="r_upper"/>
    <origin xyz="0.1 -0.25 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <link name="r_upper">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 1.2 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.003"/>
    </inertial>
  </link>

  <joint name="b_right2" type="revolute">
    <parent link="r_upper"/>
    <child link="r_lower"/>
    <origin xyz="0.3 0 0" rpy="0 0 -0.4"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" effort="30" velocity="3"/>
  </joint>
  <link name="r_lower">
    <inertial>
      <origin xyz="0.12 0.01 -0.01" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0030" ixy="0.0004" ixz="-0.0002" iyy="0.0110" iyz="0.0001" izz="0.0105"/>
    </inertial>
  </link>

  <joint name="b_right_tool" type="fixed">
    <parent link="r_lower"/>
    <child link="r_tool"/>
    <origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="r_tool">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00005"/>
    </inertial>
  </link>
</robot>
