<?xml version="1.0"?>
<!-- Generated from assets/rv80.toml by `teleassist robot urdf`; do not edit. -->
<!-- RV80 (proxy geometry) -->
<robot name="rv80">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="flange"/>
  <link name="tcp"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.879793265791" upper="2.879793265791" velocity="2.617993877991" effort="0"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.2 0 0.68" rpy="-1.570796326795 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.221730476396" upper="1.675516081915" velocity="2.094395102393" effort="0"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <origin xyz="0 -0.89 0" rpy="0 0 -1.570796326795"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.047197551197" upper="1.134464013796" velocity="2.094395102393" effort="0"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <origin xyz="0.15 0 0" rpy="-1.570796326795 0 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.490658503989" upper="3.490658503989" velocity="3.926990816987" effort="0"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <origin xyz="0 0 0.88" rpy="1.570796326795 0 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094395102393" upper="2.094395102393" velocity="2.356194490192" effort="0"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <origin xyz="0 0 0" rpy="-1.570796326795 0 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28318530718" upper="6.28318530718" velocity="5.759586531581" effort="0"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <origin xyz="0 0 0.14" rpy="0 0 0"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="tcp_joint" type="fixed">
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <parent link="flange"/>
    <child link="tcp"/>
  </joint>
</robot>
