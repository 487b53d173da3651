<?xml version="1.0"?>
<robot name="massless">
  <link name="base"/>
  <link name="hollow"/>
  <link name="forearm"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tip"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="hollow"/><axis xyz="0 0 1"/><limit effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="hollow"/><child link="forearm"/><axis xyz="0 1 0"/><limit effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="forearm"/><child link="tip"/><axis xyz="1 0 0"/><limit effort="1" velocity="1"/></joint>
</robot>
