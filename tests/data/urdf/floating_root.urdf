<?xml version="1.0"?>
<robot name="floating_root">
  <link name="world"/>
  <link name="trunk"><inertial><origin xyz="0.01 0 0.02"/><mass value="5"/><inertia ixx="0.1" iyy="0.2" izz="0.25" ixy="0" ixz="0.01" iyz="0"/></inertial></link>
  <link name="leg"><inertial><origin xyz="0 0 -0.1"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="root" type="floating"><parent link="world"/><child link="trunk"/></joint>
  <joint name="hip" type="revolute"><parent link="trunk"/><child link="leg"/><origin xyz="0.2 0.1 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
