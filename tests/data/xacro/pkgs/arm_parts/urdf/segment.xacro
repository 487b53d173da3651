<?xml version="1.0"?>
<!-- A link and the revolute joint that carries it: the macro of the xacro tests. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="segment" params="name parent length mass axis:='0 0 1'">
    <joint name="${name}_joint" type="revolute">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <origin xyz="0 0 ${length}" rpy="0 0 0"/>
      <axis xyz="${axis}"/>
      <limit lower="-2" upper="2" velocity="3" effort="40"/>
    </joint>
    <link name="${name}">
      <inertial>
        <origin xyz="0 0 ${length / 2}"/>
        <mass value="${mass}"/>
        <inertia ixx="${mass * length * length / 12}" iyy="${mass * length * length / 12}"
                 izz="0.001" ixy="0" ixz="0" iyz="0"/>
      </inertial>
    </link>
  </xacro:macro>
</robot>
