<?xml version="1.0"?>
<!--
  Pallet changer of a precision horizontal machining centre: the example of Zhou et al.,
  "Kinematic accuracy mapping of NC machine tools based on meta-action units" (2020).
  Four meta-action units in series, E = g01 g12 g23 g34:
    A1  rotary-cylinder piston, translation (lifts the pallet frame), prismatic along z
    A2  rack, translation, prismatic along x
    A3  gear, rotation, revolute about z
    A4  pallet frame, rotation, revolute about z
  As in the paper, every unit frame coincides with the bed frame at q = 0 (no lever arms);
  the visuals are offset from the frames to show the parts.
  The pallet frame (the functional frame, a leaf) is the tool; the bed is the workpiece side.
-->
<robot name="pallet_changer">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="brass"><color rgba="0.80 0.62 0.25 1"/></material>
  <material name="blue"><color rgba="0.20 0.35 0.65 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0 0 -0.30"/>
      <geometry><box size="0.90 0.90 0.20"/></geometry>
      <material name="cast"/>
    </visual>
  </link>

  <link name="piston">
    <visual>
      <origin xyz="0 0 -0.12"/>
      <geometry><cylinder radius="0.06" length="0.16"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <link name="rack">
    <visual>
      <origin xyz="0 0.16 -0.08"/>
      <geometry><box size="0.40 0.04 0.04"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <link name="gear">
    <visual>
      <origin xyz="0 0 -0.08"/>
      <geometry><cylinder radius="0.12" length="0.04"/></geometry>
      <material name="brass"/>
    </visual>
  </link>

  <link name="pallet_frame">
    <visual>
      <origin xyz="0 0 0.02"/>
      <geometry><box size="0.63 0.50 0.04"/></geometry>
      <material name="blue"/>
    </visual>
  </link>

  <joint name="A1" type="prismatic">
    <parent link="bed"/>
    <child link="piston"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.06" effort="20000" velocity="0.1"/>
  </joint>

  <joint name="A2" type="prismatic">
    <parent link="piston"/>
    <child link="rack"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.19" upper="0.19" effort="5000" velocity="0.3"/>
  </joint>

  <joint name="A3" type="revolute">
    <parent link="rack"/>
    <child link="gear"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="2000" velocity="2.0"/>
  </joint>

  <joint name="A4" type="revolute">
    <parent link="gear"/>
    <child link="pallet_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="2000" velocity="2.0"/>
  </joint>
</robot>
