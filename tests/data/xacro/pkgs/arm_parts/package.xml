<?xml version="1.0"?>
<package format="2">
  <name>arm_parts</name>
  <version>0.0.1</version>
  <description>Macros of the xacro tests, found through $(find arm_parts).</description>
  <maintainer email="kindsl@example.com">kindsl</maintainer>
  <license>BSD</license>
</package>
