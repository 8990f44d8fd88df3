<?xml version="1.0"?>
<!-- Barrett WAM 7-DOF, written from the published kinematics of the Robotics Library model
     (standard DH: d1 = 0.346, d3 = 0.55, a3 = 0.045, a4 = -0.045, d5 = 0.3, d7 = 0.06 m;
     alpha = -pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0) and the standard WAM joint limits.
     Joint i rotates about z of DH frame i-1; each joint origin is the constant part of the
     previous DH row, Tz(d) Tx(a) Rx(alpha), i.e. xyz = "a 0 d", rpy = "alpha 0 0".
     Collision geometry: capsules ("*_capsule" cylinders) and spheres. Only the end-effector
     (a force-sensing rod with a spherical tip) senses contact. The rod is 0.24 m from the
     flange to the tip centre so that the tip reaches the back of a 0.12 m deep opening with
     the wrist (non-sensing) well outside it; with a 0.14 m rod the wrist sphere was 2.5 cm in
     front of the opening when the tip touched its back and hit the rim at the slightest tilt. -->
<robot name="wam7">
  <link name="wam_base">
    <collision name="base_capsule"><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.12" length="0.2"/></geometry></collision>
  </link>
  <link name="wam_link1"/>
  <link name="wam_link2">
    <collision><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <link name="wam_link3">
    <collision name="upper_arm_capsule"><origin xyz="0 0 0.3"/><geometry><cylinder radius="0.06" length="0.4"/></geometry></collision>
  </link>
  <link name="wam_link4">
    <collision><geometry><sphere radius="0.08"/></geometry></collision>
  </link>
  <link name="wam_link5">
    <collision name="forearm_capsule"><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.045" length="0.2"/></geometry></collision>
  </link>
  <link name="wam_link6">
    <collision><geometry><sphere radius="0.055"/></geometry></collision>
  </link>
  <link name="wam_link7"/>
  <link name="rod">
    <collision name="rod_capsule"><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.015" length="0.2"/></geometry></collision>
  </link>
  <link name="tip">
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>

  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/><child link="wam_link1"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2"/>
  </joint>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/><child link="wam_link2"/><origin xyz="0 0 0.346" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="2"/>
  </joint>
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/><child link="wam_link3"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45" velocity="2"/>
  </joint>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/><child link="wam_link4"/><origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2"/>
  </joint>
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/><child link="wam_link5"/><origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="10" velocity="2"/>
  </joint>
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/><child link="wam_link6"/><origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="2"/>
  </joint>
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/><child link="wam_link7"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="10" velocity="2"/>
  </joint>
  <joint name="wam_flange" type="fixed">
    <parent link="wam_link7"/><child link="rod"/><origin xyz="0 0 0.06"/>
  </joint>
  <joint name="rod_tip" type="fixed">
    <parent link="rod"/><child link="tip"/><origin xyz="0 0 0.24"/>
  </joint>
</robot>
