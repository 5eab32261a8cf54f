<?xml version="1.0" ?>
<!-- ajar example (CC0) in PartNet-Mobility's layout: y up, the face toward +z, normalised to
     1 unit tall, limits without velocity. Written by docs/examples/objects/make_fixtures.py. -->
<robot name="partnet_dresser">
  <link name="base"/>
  <link name="link_0">
    <visual name="dresser_body-1"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-1.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-1.obj"/></geometry></collision>
  </link>
  <joint name="joint_base" type="fixed"><origin rpy="0 0 0" xyz="0 0 0"/><child link="link_0"/><parent link="base"/></joint>
  <link name="link_1">
    <visual name="drawer_front-2"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-2.obj"/></geometry></visual>
    <visual name="drawer_box-3"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-3.obj"/></geometry></visual>
    <visual name="handle-4"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-4.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-2.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-3.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-4.obj"/></geometry></collision>
  </link>
  <joint name="joint_0" type="prismatic">
    <origin xyz="0 0.180 0"/>
    <axis xyz="0 0 1"/>
    <child link="link_1"/>
    <parent link="link_0"/>
    <limit lower="0" upper="0.352"/>
  </joint>
  <link name="link_2">
    <visual name="drawer_front-5"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-5.obj"/></geometry></visual>
    <visual name="drawer_box-6"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-6.obj"/></geometry></visual>
    <visual name="handle-7"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-7.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-5.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-6.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-7.obj"/></geometry></collision>
  </link>
  <joint name="joint_1" type="prismatic">
    <origin xyz="0 0.480 0"/>
    <axis xyz="0 0 1"/>
    <child link="link_2"/>
    <parent link="link_0"/>
    <limit lower="0" upper="0.352"/>
  </joint>
  <link name="link_3">
    <visual name="drawer_front-8"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-8.obj"/></geometry></visual>
    <visual name="drawer_box-9"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-9.obj"/></geometry></visual>
    <visual name="handle-10"><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-10.obj"/></geometry></visual>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-8.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-9.obj"/></geometry></collision>
    <collision><origin xyz="0 0 0"/><geometry><mesh filename="textured_objs/original-10.obj"/></geometry></collision>
  </link>
  <joint name="joint_2" type="prismatic">
    <origin xyz="0 0.780 0"/>
    <axis xyz="0 0 1"/>
    <child link="link_3"/>
    <parent link="link_0"/>
    <limit lower="0" upper="0.352"/>
  </joint>
</robot>
