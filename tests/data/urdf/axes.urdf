<?xml version="1.0"?>
<robot name="axes">
  <link name="base"><inertial><origin xyz="0.1 0 0" rpy="0.3 0 0"/><mass value="2"/><inertia ixx="0.2" iyy="0.3" izz="0.4" ixy="0.01" ixz="0" iyz="0.02"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0.1 0.2 0.3" rpy="0.1 0.2 0.3"/><mass value="1.5"/><inertia ixx="0.05" iyy="0.06" izz="0.07" ixy="0.001" ixz="-0.002" iyz="0.003"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 0.25" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.04" iyy="0.04" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2_tool"><inertial><origin xyz="0.05 0 0" rpy="1.0 0 0.5"/><mass value="0.3"/><inertia ixx="0.002" iyy="0.003" izz="0.004" ixy="0" ixz="0.0001" iyz="0"/></inertial></link>
  <link name="l2_tool_tip"/>
  <link name="l3"><inertial><origin xyz="0.02 -0.01 0.1" rpy="0 0.4 0"/><mass value="0.8"/><inertia ixx="0.01" iyy="0.012" izz="0.008" ixy="0" ixz="0" iyz="0.0005"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.003" iyy="0.003" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l5"><inertial><mass value="0.4"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="skewed" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.5 -0.4 1.2"/>
    <axis xyz="0.36 -0.48 0.8"/><limit lower="-1.5" upper="1.5" effort="10" velocity="2"/>
  </joint>
  <joint name="negative_z" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.4" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 -1"/><limit lower="-2" upper="2" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="l2"/><child link="l2_tool"/>
    <origin xyz="0.1 0.05 0.5" rpy="0.2 0.3 -0.7"/>
  </joint>
  <joint name="tool_tip" type="fixed">
    <parent link="l2_tool"/><child link="l2_tool_tip"/>
    <origin xyz="0 0 0.1" rpy="3.14159 0 0"/>
  </joint>
  <joint name="default_axis" type="continuous">
    <parent link="l2_tool"/><child link="l3"/>
    <origin xyz="0.2 0 0" rpy="0 0 0.3"/>
  </joint>
  <joint name="negative_y" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0.1 0.2"/>
    <axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="5" velocity="1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.1" rpy="0.1 0 0"/>
    <axis xyz="-0.6 0 0.8"/><limit lower="0" upper="0.3" effort="50" velocity="0.5"/>
  </joint>
</robot>
