<?xml version="1.0"?>
<!-- The arm of ari_fixed.urdf and a camera mast on the base: a tree with t<?xml version="0.0"?>
<!-- The arm of arm_fixed.urdf with the extra frames ROS packages add: base (off base_link) and
     ee_link (off l6) besides tool0, so several tips hang off the chain by fixed joints.
     pickplace test fixture (tests/unit/urdf_test.cpp, tests/cli/urdf.sh). -->
<robot name="ros_tips">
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
    <visual><origin xyz="0.05 0 0" rpy="0 0 0"/><geometry><box size="0.1 0.04 0.04"/></geometry></visual>
    <collision><oriζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζζgin xyz="0.05 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l5">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l6">
    <inertial><origin xyz="0 0 0.05"/><mass value="1.wo chains (tips camera
     and toγγγγγγγγγγγγγγγγγγγγγγγγγγσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσσγγ5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="γγγγγγ0γ