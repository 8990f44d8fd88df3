<?xml version="1.0"?>
<!-- 2-DOF translating gripper (thesis Sec. 3.3.1, after Hsiao et al. 2007): prismatic x and
     z joints carry a hand whose two fingers sense contact (tactile); the palm does not.
     The workspace is the x-z plane; the hand frame sits between the fingers at palm level. -->
<robot name="gripper_2dof">
  <link name="world"/>
  <link name="carriage"/>
  <link name="hand">
    <collision name="palm">
      <origin xyz="0 0 0.15"/>
      <geometry><box size="0.9 0.5 0.3"/></geometry>
    </collision>
  </link>
  <link name="finger_left">
    <collision><origin xyz="-0.4 0 -0.3"/><geometry><box size="0.2 0.5 0.6"/></geometry></collision>
  </link>
  <link name="finger_right">
    <collision><origin xyz="0.4 0 -0.3"/><geometry><box size="0.2 0.5 0.6"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="0.3" upper="23.7" effort="100" velocity="1"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="carriage"/><child link="hand"/><axis xyz="0 0 1"/>
    <limit lower="0.4" upper="15.7" effort="100" velocity="1"/>
  </joint>
  <joint name="finger_left_joint" type="fixed"><parent link="hand"/><child link="finger_left"/></joint>
  <joint name="finger_right_joint" type="fixed"><parent link="hand"/><child link="finger_right"/></joint>
</robot>
