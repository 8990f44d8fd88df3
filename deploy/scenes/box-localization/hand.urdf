<?xml version="1.0"?>
<!-- A hand that translates in the table plane (x lateral, y towards the box) with two contact
     sensing fingers, standing in for the thesis' WAM with the RBO Hand 2 (Sec. 4.3.3), of
     which only the partially inflated index and little fingers sensed contact. The palm
     (non-sensing) is 0.14 m wide; the fingers, 0.08 m apart, reach 0.10 m ahead of the hand
     frame. Decision: the arm is not modelled -- the experiment is about where the hand ends
     relative to the box, and a planar hand makes that error the policy's alone. -->
<robot name="hand_2dof_two_fingers">
  <link name="world"/>
  <link name="carriage"/>
  <link name="hand">
    <collision name="palm"><origin xyz="0 0 0"/><geometry><box size="0.14 0.04 0.04"/></geometry></collision>
  </link>
  <link name="index_finger">
    <collision><origin xyz="0.04 0.06 0"/><geometry><box size="0.02 0.08 0.03"/></geometry></collision>
  </link>
  <link name="little_finger">
    <collision><origin xyz="-0.04 0.06 0"/><geometry><box size="0.02 0.08 0.03"/></geometry></collision>
  </link>
  <joint name="x" type="prismatic">
    <parent link="world"/><child link="carriage"/><axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="0.3" effort="100" velocity="0.2"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="carriage"/><child link="hand"/><axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="0.3" effort="100" velocity="0.2"/>
  </joint>
  <joint name="index_joint" type="fixed"><parent link="hand"/><child link="index_finger"/></joint>
  <joint name="little_joint" type="fixed"><parent link="hand"/><child link="little_finger"/></joint>
</robot>
