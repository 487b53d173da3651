<?xml version="1.0"?>
<!-- Two segments on a base: an argument, a relative include, an include through
     $(find pkg) and a macro. two_link.urdf is its expansion with the defaults. -->
<robot name="two_link" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="upper_length" default="0.5"/>
  <xacro:property name="upper" value="$(arg upper_length)"/>
  <xacro:include filename="parts/base.xacro"/>
  <xacro:include filename="$(find arm_parts)/urdf/segment.xacro"/>
  <xacro:segment name="upper" parent="base_link" length="${upper}" mass="1.5"/>
  <xacro:segment name="lower" parent="upper" length="0.4" mass="1.0" axis="0 1 0"/>
  <link name="tool"/>
  <joint name="tool_fixed" type="fixed">
    <parent link="lower"/>
    <child link="tool"/>
    <origin xyz="0 0 0.4"/>
  </joint>
</robot>
