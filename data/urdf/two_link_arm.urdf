<?xml version="1.0"?>
<!-- A planar two-link arm for the command examples (`bodytwin model dynamics --help`):
     shoulder and elbow revolute about y, fixed base; upper arm 0.30 m / 2 kg and
     forearm 0.25 m / 1.5 kg, each a uniform rod (I = m l^2 / 12 about its centre). -->
<robot name="two_link_arm">
  <link name="base"/>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 -0.15"/>
      <mass value="2.0"/>
      <inertia ixx="0.015" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 -0.125"/>
      <mass value="1.5"/>
      <inertia ixx="0.0078125" ixy="0" ixz="0" iyy="0.0078125" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="200" velocity="10"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 -0.30"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.6" effort="100" velocity="10"/>
  </joint>
</robot>
