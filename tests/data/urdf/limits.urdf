<?xml version="1.0"?>
<!-- Joint limits of every kind, and joints without some: tests/test_joint_limits.py -->
<robot name="limits">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l2"><inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l3"><inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="l4"><inertial><mass value="1.0"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool"/>
  <joint name="j_rev" type="revolute">
    <parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="2.25" velocity="3.5" effort="40"/>
  </joint>
  <joint name="j_cont" type="continuous">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit velocity="7.0" effort="12.5"/>
  </joint>
  <joint name="j_pri" type="prismatic">
    <parent link="l2"/><child link="l3"/><origin xyz="0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.3" velocity="0.5" effort="100"/>
  </joint>
  <joint name="j_free" type="revolute">
    <parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="l4"/><child link="tool"/><origin xyz="0.05 0 0.1"/>
  </joint>
</robot>
