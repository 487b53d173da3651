<?xml version="1.0"?>
<robot name="typo">
  <link name="base"/>
  <link name="upper_arm"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="uper_arm"/>
    <axis xyz="0 0 1"/><limit effort="1" velocity="1"/>
  </joint>
</robot>
