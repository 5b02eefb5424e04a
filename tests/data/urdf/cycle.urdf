<?xml version="1.0"?>
<!-- Found by fuzz_urdf: joint j2 has l2 as both parent and child, a loop urdfdom 3.0.1 does not refuse (the reader walked it for ever). tests/unit/urdf_test.cpp: UrdfRead.ACycleOfLinksIsRefused. -->
<!-- A 6R arm with a spherical wrist (axes 4, 5, 6 meet), written as xacro would: fixed joints at the
     base (world -> base_link) and the tool (l6 -> tool0), inertial, gazebo and transmission elements,
     one mesh that is here (meshes/tetra.stl) and package:// meshes that are not.
     pickplace test fixture (tests/unit/urdf_test.cpp, tests/cli/urdf.sh). -->
<robot name="arm_fixed">
  <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
  <link name="world"/>
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0 0 0.02" rpy="0 0 0"/><geometry><mesh filename="meshes/tetra.stl" scale="0.1 0.1 0.1"/></geometry><material name="grey"><color rgba="0.5 0.5 0.55 1"/></material></visual>
    <collision><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <link name="l1">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://fixture_description/meshes/visual/upper_arm.dae"/></geometry></visual>
    <collision><geometry><mesh filename="package://fixture_description/meshes/collision/upper_arm.stl"/></geometry></collision>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="005 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.04 0.04"/></geometry></visual>
    <collision><origin xyz="0.05 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l5">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l6">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="tool0"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0.1 0.2 0.05" rpy="0 0 0.3"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" velocity="2.0" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l2"/>
    <child link="l2"/>
    <origin xyz="0 0.05 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.0" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="2.5" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.1 -0.05 0.05" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" velocity="3.0" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>?    <origin xyz="0.15 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="3.0" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j6" type="continuous">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit velocity="4.0" effort="100"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="flange_to_tool0" type="fixed">
    <parent link="l6"/>
    <child link="tool0"/>
    <origin xyz="0.02 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <transmission name="j1_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>hardware_interface/PositionJointInterface</hardwareInterface></joint>
    <actuator name="j1_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="l1"><material>Gazebo/Orange</material><selfCollide>false</selfCollide></gazebo>
  <gazebo><plugin name="ros_control" filename="libgazebo_ros_control.so"/></gazebo>
</robot>
