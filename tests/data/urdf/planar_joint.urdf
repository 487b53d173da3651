<?xml version="1.0"?>
<robot name="planar">
  <link name="base"/>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="plane" type="planar"><parent link="base"/><child link="slider"/><axis xyz="0 0 1"/></joint>
</robot>
