<?xml version="1.0"?>
<!-- ajar example (CC0) of plain URDF primitives: a cupboard of boards, a right-hinged door with
     a knob near its top corner, a drawer with a bar along its top edge. x forward, z up.
     Written by docs/examples/objects/make_fixtures.py. -->
<robot name="cupboard">
  <material name="cream"><color rgba="0.86 0.8 0.66 1"/></material>
  <material name="blue"><color rgba="0.2 0.3 0.55 1"/></material>
  <material name="black"><color rgba="0.08 0.08 0.08 1"/></material>
  <link name="base_link"/>
  <link name="body">
    <visual><origin xyz="-0.2250 -0.2910 0.4750"/><geometry><box size="0.4500 0.0180 0.9500"/></geometry><material name="cream"/></visual>
    <visual><origin xyz="-0.2250 0.2910 0.4750"/><geometry><box size="0.4500 0.0180 0.9500"/></geometry><material name="cream"/></visual>
    <visual><origin xyz="-0.2250 0.0000 0.9410"/><geometry><box size="0.4500 0.6000 0.0180"/></geometry><material name="cream"/></visual>
    <visual><origin xyz="-0.2250 0.0000 0.0090"/><geometry><box size="0.4500 0.6000 0.0180"/></geometry><material name="cream"/></visual>
    <visual><origin xyz="-0.4410 0.0000 0.4750"/><geometry><box size="0.0180 0.6000 0.9500"/></geometry><material name="cream"/></visual>
  </link>
  <joint name="fixed_body" type="fixed"><parent link="base_link"/><child link="body"/></joint>
  <link name="door">
    <inertial><mass value="2.0"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual name="door_panel"><origin xyz="0.01 -0.297 0.3"/><geometry><box size="0.02 0.594 0.6"/></geometry><material name="blue"/></visual>
    <visual name="knob"><origin xyz="0.035 -0.54 0.53" rpy="0 1.5708 0"/><geometry><cylinder radius="0.016" length="0.03"/></geometry><material name="black"/></visual>
  </link>
  <joint name="door_hinge" type="revolute">
    <origin xyz="0 0.297 0.33"/>
    <parent link="body"/><child link="door"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.7" effort="5" velocity="1"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="drawer">
    <inertial><mass value="1.2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual name="drawer_front"><origin xyz="0.01 0 0"/><geometry><box size="0.02 0.594 0.28"/></geometry><material name="blue"/></visual>
    <visual name="drawer_handle"><origin xyz="0.035 0 0.115" rpy="1.5708 0 0"/><geometry><cylinder radius="0.007" length="0.4"/></geometry><material name="black"/></visual>
  </link>
  <joint name="drawer_slide" type="prismatic">
    <origin xyz="0 0 0.16"/>
    <parent link="body"/><child link="drawer"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.32" effort="5" velocity="1"/>
    <dynamics damping="1.0" friction="0.3"/>
  </joint>
</robot>
