<?xml version="1.0"?>
<!-- A test robot whose TCP reaches any pose: x, y, z slides, then yaw, pitch, roll and a
     spin about the tool x axis (7 arm joints, like the Panda the fixture automaton was
     written for), and a finger that is not on the TCP's path. -->
<robot name="gantry">
  <link name="base"/>
  <link name="lx"/>
  <link name="ly"/>
  <link name="lz"/>
  <link name="lyaw"/>
  <link name="lpitch"/>
  <link name="lroll"/>
  <link name="tool"/>
  <link name="finger"/>
  <joint name="x" type="prismatic">
    <parent link="base"/><child link="lx"/><axis xyz="1 0 0"/>
    <limit lower="-5" upper="5" effort="100" velocity="1"/>
  </joint>
  <joint name="y" type="prismatic">
    <parent link="lx"/><child link="ly"/><axis xyz="0 1 0"/>
    <limit lower="-5" upper="5" effort="100" velocity="1"/>
  </joint>
  <joint name="z" type="prismatic">
    <parent link="ly"/><child link="lz"/><axis xyz="0 0 1"/>
    <limit lower="-5" upper="5" effort="100" velocity="1"/>
  </joint>
  <joint name="yaw" type="revolute">
    <parent link="lz"/><child link="lyaw"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="3"/>
  </joint>
  <joint name="pitch" type="revolute">
    <parent link="lyaw"/><child link="lpitch"/><axis xyz="0 1 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="3"/>
  </joint>
  <joint name="roll" type="revolute">
    <parent link="lpitch"/><child link="lroll"/><axis xyz="1 0 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="3"/>
  </joint>
  <joint name="spin" type="revolute">
    <parent link="lroll"/><child link="tool"/><axis xyz="1 0 0"/>
    <limit lower="-6.3" upper="6.3" effort="100" velocity="3"/>
  </joint>
  <joint name="finger" type="prismatic">
    <parent link="tool"/><child link="finger"/><origin xyz="0.05 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.2"/>
  </joint>
</robot>
