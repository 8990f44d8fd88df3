<?xml version="1.0"?>
<!-- Uman-like 10-DOF mobile manipulator: a holonomic base (prismatic x, prismatic y,
     revolute yaw) carrying the 7-DOF WAM of wam-wall-deepening/wam7.urdf (same kinematics,
     limits, collision capsules and 0.24 m sensing rod) mounted 0.5 m above the floor. Only
     the end-effector rod and tip sense contact. -->
<robot name="uman10">
  <link name="world"/>
  <link name="base_x"/>
  <link name="base_y"/>
  <link name="base">
    <collision><origin xyz="0 0 0.25"/><geometry><box size="0.5 0.5 0.5"/></geometry></collision>
  </link>
  <joint name="base_px" type="prismatic"><parent link="world"/><child link="base_x"/><axis xyz="1 0 0"/><limit lower="-1.0" upper="0.6" effort="100" velocity="1"/></joint>
  <joint name="base_py" type="prismatic"><parent link="base_x"/><child link="base_y"/><axis xyz="0 1 0"/><limit lower="-1.0" upper="1.0" effort="100" velocity="1"/></joint>
  <joint name="base_yaw" type="revolute"><parent link="base_y"/><child link="base"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="100" velocity="1"/></joint>
  <joint name="arm_mount" type="fixed"><parent link="base"/><child link="wam_base"/><origin xyz="0.15 0 0.5"/></joint>

  <link name="wam_base">
    <collision name="base_capsule"><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.1" length="0.1"/></geometry></collision>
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
