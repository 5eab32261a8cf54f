<?xml version="1.0"?>
<!-- A ROS 2 package holding a cabinet description, laid out as such packages are (urdf/ beside
     meshes/). Written for ajar's tests. -->
<package format="3">
  <name>test_cabinet_description</name>
  <version>0.1.0</version>
  <description>A test cabinet for ajar's URDF import.</description>
  <maintainer email="ajar@example.com">ajar</maintainer>
  <license>MIT</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
</package>
