<?xml version="1.0"?>
<!-- 2-DOF translating gripper with tactile fingers and fingertips (thesis Fig. 4.5 left, after
     Koval et al. 2020): prismatic x and z joints carry a palm (no sensing) and two fingers,
     each a finger and a fingertip link that sense contact separately. The hand frame sits
     at the palm's underside between the fingers; the fingertips end 0.6 below it and the
     fingers leave a 1.3 wide gap. -->
<robot name="gripper_2dof_tactile">
  <link name="world"/>
  <link name="carriage"/>
  <link name="hand">
    <collision name="palm">
      <origin xyz="0 0 0.15"/>
      <geometry><box size="1.7 0.5 0.3"/></geometry>
    </collision>
  </link>
  <link name="finger_left">
    <collision><origin xyz="-0.75 0 -0.25"/><geometry><box size="0.2 0.5 0.5"/></geometry></collision>
  </link>
  <link name="fingertip_left">
    <collision><origin xyz="-0.75 0 -0.55"/><geometry><box size="0.2 0.5 0.1"/></geometry></collision>
  </link>
  <link name="finger_right">
    <collision><origin xyz="0.75 0 -0.25"/><geometry><box size="0.2 0.5 0.5"/></geometry></collision>
  </link>
  <link name="fingertip_right">
    <collision><origin xyz="0.75 0 -0.55"/><geometry><box size="0.2 0.5 0.1"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="0.0" upper="10.0" effort="100" velocity="1"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage"/><child link="hand"/><axis xyz="0 0 1"/>
    <limit lower="0.3" upper="5.0" effort="100" velocity="1"/>
  </joint>
  <joint name="finger_left_joint" type="fixed"><parent link="hand"/><child link="finger_left"/></joint>
  <joint name="fingertip_left_joint" type="fixed"><parent link="finger_left"/><child link="fingertip_left"/></joint>
  <joint name="finger_right_joint" type="fixed"><parent link="hand"/><child link="finger_right"/></joint>
  <joint name="fingertip_right_joint" type="fixed"><parent link="finger_right"/><child link="fingertip_right"/></joint>
</robot>
