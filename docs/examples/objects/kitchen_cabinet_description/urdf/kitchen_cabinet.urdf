<?xml version="1.0"?>
<!-- ajar example (CC0): a base cabinet with a door pair, in ROS package layout. Written by
     docs/examples/objects/make_fixtures.py. x forward (the face), z up. -->
<robot name="kitchen_cabinet">
  <material name="laminate"><color rgba="0.82 0.82 0.8 1"/></material>
  <link name="base_link"/>
  <link name="carcass">
    <visual><geometry><mesh filename="package://kitchen_cabinet_description/meshes/carcass.obj"/></geometry><material name="laminate"/></visual>
    <collision><origin xyz="-0.28 0 0.36"/><geometry><box size="0.56 0.8 0.72"/></geometry></collision>
  </link>
  <joint name="base_to_carcass" type="fixed"><parent link="base_link"/><child link="carcass"/></joint>
  <link name="left_door">
    <inertial><mass value="2.4"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
    <visual name="left_door_panel"><geometry><mesh filename="package://kitchen_cabinet_description/meshes/door_left.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://kitchen_cabinet_description/meshes/door_left.obj"/></geometry></collision>
  </link>
  <link name="left_door_handle">
    <visual><geometry><mesh filename="package://kitchen_cabinet_description/meshes/d_pull.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://kitchen_cabinet_description/meshes/d_pull.obj"/></geometry></collision>
  </link>
  <joint name="left_door_handle_mount" type="fixed">
    <origin xyz="0.02 0.3570 0.52"/><parent link="left_door"/><child link="left_door_handle"/>
  </joint>
  <joint name="left_door_hinge" type="revolute">
    <origin xyz="0.0 -0.3980 0.01"/>
    <parent link="carcass"/><child link="left_door"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="1.9" effort="5" velocity="1"/>
    <dynamics damping="0.4" friction="0.15"/>
  </joint>
  <link name="right_door">
    <inertial><mass value="2.4"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
    <visual name="right_door_panel"><geometry><mesh filename="package://kitchen_cabinet_description/meshes/door_right.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://kitchen_cabinet_description/meshes/door_right.obj"/></geometry></collision>
  </link>
  <link name="right_door_handle">
    <visual><geometry><mesh filename="package://kitchen_cabinet_description/meshes/d_pull.obj"/></geometry></visual>
    <collision><geometry><mesh filename="package://kitchen_cabinet_description/meshes/d_pull.obj"/></geometry></collision>
  </link>
  <joint name="right_door_handle_mount" type="fixed">
    <origin xyz="0.02 -0.3570 0.52"/><parent link="right_door"/><child link="right_door_handle"/>
  </joint>
  <joint name="right_door_hinge" type="revolute">
    <origin xyz="0.0 0.3980 0.01"/>
    <parent link="carcass"/><child link="right_door"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.9" effort="5" velocity="1"/>
    <dynamics damping="0.4" friction="0.15"/>
  </joint>
</robot>
