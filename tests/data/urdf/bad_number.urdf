<?xml version="1.0"?>
<robot name="num">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/>
    <origin xyz="0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit effort="1" velocity="1"/>
  </joint>
</robot>
