<?xml version="1.0"?>
<robot name="leg">
  <link name="pelvis">
    <inertial><origin xyz="0 0 0.05" rpy="0 0 0"/><mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.08"/></inertial>
  </link>
  <joint name="pelvis_frame_joint" type="fixed"><parent link="pelvis"/><child link="pelvis_frame"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/></joint>
  <link name="pelvis_frame"/>
  <joint name="hip_flexion_r" type="revolute"><parent link="pelvis"/><child link="thigh_r"/>
    <origin xyz="0 -0.08 -0.05" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="2.0" effort="300" velocity="10"/></joint>
  <link name="thigh_r">
    <inertial><origin xyz="0 0 -0.2" rpy="0.1 0 0"/><mass value="7.5"/>
      <inertia ixx="0.12" ixy="0.001" ixz="0" iyy="0.12" iyz="0" izz="0.03"/></inertial>
  </link>
  <joint name="knee_angle_r" type="continuous"><parent link="thigh_r"/><child link="shank_r"/>
    <origin xyz="0 0 -0.42" rpy="0 0 0"/><axis xyz="0 -1 0"/></joint>
  <link name="shank_r">
    <inertial><origin xyz="0 0 -0.18"/><mass value="3.2"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="marker_RKNE_joint" type="fixed"><parent link="thigh_r"/><child link="marker_RKNE"/>
    <origin xyz="0 -0.05 -0.42"/></joint>
  <link name="marker_RKNE"/>
  <joint name="ankle_slide_r" type="prismatic"><parent link="shank_r"/><child link="foot_r"/>
    <origin xyz="0 0 -0.4"/><axis xyz="0 0 1"/><limit lower="-0.01" upper="0.01" effort="0" velocity="0"/></joint>
  <link name="foot_r">
    <inertial><mass value="1"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <bodytwin version="1">
    <group name="hip_r" dofs="hip_flexion_r" order="y"/>
    <group name="knee_r" dofs="knee_angle_r"/>
    <segment name="thigh_r" link="thigh_r"/>
    <segment name="shank_r" link="shank_r"/>
  </bodytwin>
</robot>
