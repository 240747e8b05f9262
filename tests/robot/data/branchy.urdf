<?xml version="1.0"?>
<!-- Synthetic test tree for ocelot_robot (not a real robot). Exercises: several branches,
     revolute / continuous / prismatic joints, non-unit and oblique axes, rotated joint origins,
     rotated inertial frames, fixed joints with massive children, a locked revolute joint
     (leg_lock), massless frames (sole, sensor). Controlled joints used by the tests:
     arm_1 arm_2 arm_slide arm_spin leg_1 leg_2 leg_3 slider. -->
<robot name="branchy">
  <link name="trunk">
    <inertial>
      <origin xyz="0.02 -0.01 0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="4.0"/>
      <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.03"/>
    </inertial>
  </link>
  <link name="sensor"/>
  <joint name="sensor_fixed" type="fixed">
    <origin xyz="0.1 0.0 0.2" rpy="0 0.5 0"/>
    <parent link="trunk"/>
    <child link="sensor"/>
  </joint>

  <!-- arm branch -->
  <link name="arm_a">
    <inertial>
      <origin xyz="0.0 0.05 0.01" rpy="0.3 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" ixy="0.0002" ixz="0.0" iyy="0.003" iyz="-0.0003" izz="0.002"/>
    </inertial>
  </link>
  <joint name="arm_1" type="revolute">
    <origin xyz="0.05 0.15 0.3" rpy="0.2 0.1 -0.4"/>
    <axis xyz="0 2 0"/>
    <parent link="trunk"/>
    <child link="arm_a"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
  <link name="arm_b">
    <inertial>
      <origin xyz="0.01 0.0 -0.12" rpy="0 0.4 0.2"/>
      <mass value="0.9"/>
      <inertia ixx="0.006" ixy="-0.0001" ixz="0.0004" iyy="0.005" iyz="0.0" izz="0.0015"/>
    </inertial>
  </link>
  <joint name="arm_2" type="revolute">
    <origin xyz="0.0 0.1 0.0" rpy="-0.3 0.0 0.7"/>
    <axis xyz="0.6 0 0.8"/>
    <parent link="arm_a"/>
    <child link="arm_b"/>
    <limit lower="-2" upper="2" effort="10" velocity="3"/>
  </joint>
  <link name="arm_c">
    <inertial>
      <origin xyz="0.0 0.02 -0.05" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="arm_slide" type="prismatic">
    <origin xyz="0.0 0.0 -0.2" rpy="0.1 0.2 0.3"/>
    <axis xyz="0.2 -0.3 1"/>
    <parent link="arm_b"/>
    <child link="arm_c"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="0.5"/>
  </joint>
  <link name="arm_tip">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0.5"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="arm_tip_fixed" type="fixed">
    <origin xyz="0.0 0.0 -0.1" rpy="0.5 0 0"/>
    <parent link="arm_c"/>
    <child link="arm_tip"/>
  </joint>
  <link name="arm_wheel">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0012"/>
    </inertial>
  </link>
  <joint name="arm_spin" type="continuous">
    <origin xyz="0.05 0.0 -0.1" rpy="0 1.2 0"/>
    <axis xyz="0 0 1"/>
    <parent link="arm_b"/>
    <child link="arm_wheel"/>
  </joint>

  <!-- leg branch with a locked joint in the middle -->
  <link name="leg_a">
    <inertial>
      <origin xyz="0.0 0.0 -0.1" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.02" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="leg_1" type="revolute">
    <origin xyz="0.0 -0.08 -0.1" rpy="3.14159265 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="trunk"/>
    <child link="leg_a"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="leg_b">
    <inertial>
      <origin xyz="0.01 0.0 -0.15" rpy="0.2 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.015" ixy="0.0005" ixz="0" iyy="0.014" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="leg_2" type="revolute">
    <origin xyz="0.0 0.0 -0.2" rpy="0 0 1.0"/>
    <axis xyz="0 1 0"/>
    <parent link="leg_a"/>
    <child link="leg_b"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="leg_c">
    <inertial>
      <origin xyz="0.0 0.01 -0.1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.008" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="leg_lock" type="revolute">
    <origin xyz="0.0 0.0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="leg_b"/>
    <child link="leg_c"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="foot">
    <inertial>
      <origin xyz="0.04 0.0 -0.02" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="leg_3" type="revolute">
    <origin xyz="0.0 0.0 -0.25" rpy="0 -0.3 0"/>
    <axis xyz="1 1 0"/>
    <parent link="leg_c"/>
    <child link="foot"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="sole"/>
  <joint name="sole_fixed" type="fixed">
    <origin xyz="0.03 0.0 -0.05" rpy="0 0.3 0"/>
    <parent link="foot"/>
    <child link="sole"/>
  </joint>

  <!-- prismatic joint directly on the trunk -->
  <link name="slider">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="slider" type="prismatic">
    <origin xyz="-0.1 0.0 0.1" rpy="0 0 0.3"/>
    <axis xyz="1 0 0"/>
    <parent link="trunk"/>
    <child link="slider"/>
    <limit lower="-0.1" upper="0.1" effort="10" velocity="0.5"/>
  </joint>
</robot>
