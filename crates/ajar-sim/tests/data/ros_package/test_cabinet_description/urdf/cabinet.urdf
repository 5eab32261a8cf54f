<?xml version="1.0"?>
<!-- The test cabinet in a ROS package layout (meshes by package://) with a PartNet-Mobility style
     limit (no velocity) on the drawer: body facing -x, a right-hinged door (seen from the front) that opens
     toward negative angles, and a drawer with a mesh handle. Written for ajar's tests. -->
<robot name="test_cabinet">
  <link name="base"/>
  <link name="body">
    <visual><origin xyz="0 0 0.4"/><geometry><box size="0.5 0.6 0.8"/></geometry></visual>
  </link>
  <joint name="fix" type="fixed"><parent link="base"/><child link="body"/></joint>
  <link name="door">
    <visual><origin xyz="-0.01 0.15 0.25"/><geometry><box size="0.02 0.3 0.5"/></geometry></visual>
    <visual><origin xyz="-0.05 0.26 0.3" rpy="0 0 0"/><geometry><cylinder radius="0.006" length="0.16"/></geometry></visual>
    <visual><origin xyz="-0.035 0.26 0.24" rpy="0 1.5708 0"/><geometry><cylinder radius="0.004" length="0.03"/></geometry></visual>
  </link>
  <joint name="door_hinge" type="revolute">
    <origin xyz="-0.25 -0.3 0.05"/>
    <parent link="body"/><child link="door"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.8" upper="0" effort="10" velocity="1"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="drawer">
    <inertial><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="-0.01 0 0"/><geometry><box size="0.02 0.56 0.18"/></geometry></visual>
    <visual><origin xyz="0 0 0"/><geometry><mesh filename="package://test_cabinet_description/meshes/handle.obj"/></geometry></visual>
  </link>
  <joint name="drawer_slide" type="prismatic">
    <origin xyz="-0.25 0 0.68"/>
    <parent link="body"/><child link="drawer"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.35" effort="10"/>
  </joint>
</robot>
