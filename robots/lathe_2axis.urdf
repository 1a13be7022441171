<?xml version="1.0"?>
<!--
  Two-axis CNC lathe (flat bed, 250 mm chuck): X (cross slide, radial) 0 .. 250 mm of radius,
  Z (carriage, along the spindle) 500 mm, and the spindle as the C axis (continuous).
  The bed frame is the machine coordinate system as ISO 841 sets it for a lathe: z along the
  spindle axis (+z from the chuck towards the tailstock), x radial and horizontal, y up.
  Workpiece chain: bed -> C (spindle, about z) -> chuck -> workpiece (the part zero on the
                   spindle axis, on the part's front face).
  Tool chain:      bed -> Z (carriage, prismatic along z) -> X (cross slide, along x)
                   -> turret -> tool (the tool tip at the spindle centre height).
  The spindle axis is 1.10 m above the floor. At q = 0 every joint frame is parallel to the
  bed frame; the tool tip is at radius 50 mm, 200 mm in front of the part zero along z.
-->
<robot name="lathe_2axis">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="paint"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="part"><color rgba="0.85 0.65 0.30 1"/></material>
  <material name="carbide"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0.20 0.40 0.30"/>
      <geometry><box size="0.70 0.80 1.60"/></geometry>
      <material name="cast"/>
    </visual>
    <visual>
      <origin xyz="0 1.10 -0.30"/>
      <geometry><box size="0.60 0.60 0.40"/></geometry>
      <material name="paint"/>
    </visual>
  </link>

  <!-- C: the spindle; its frame is on the spindle axis at the spindle nose. -->
  <link name="spindle">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><cylinder radius="0.10" length="0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="C" type="continuous">
    <parent link="bed"/>
    <child link="spindle"/>
    <origin xyz="0 1.10 -0.10"/>
    <axis xyz="0 0 1"/>
    <limit effort="500" velocity="400"/>
  </joint>

  <link name="chuck">
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.125" length="0.10"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="chuck_mount" type="fixed">
    <parent link="spindle"/>
    <child link="chuck"/>
    <origin xyz="0 0 0"/>
  </joint>

  <link name="workpiece">
    <visual>
      <origin xyz="0 0 -0.075"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
      <material name="part"/>
    </visual>
  </link>
  <joint name="workpiece_clamp" type="fixed">
    <parent link="chuck"/>
    <child link="workpiece"/>
    <origin xyz="0 0 0.25"/>
  </joint>

  <!-- Z: the carriage on the bed ways, in front of the spindle axis. -->
  <link name="carriage">
    <visual>
      <origin xyz="0.25 -0.15 0"/>
      <geometry><box size="0.50 0.10 0.35"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Z" type="prismatic">
    <parent link="bed"/>
    <child link="carriage"/>
    <origin xyz="0 0.90 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.20" upper="0.30" effort="8000" velocity="0.5"/>
  </joint>

  <!-- X: the cross slide on the carriage, moving radially. -->
  <link name="cross_slide">
    <visual>
      <origin xyz="0.20 0.05 0"/>
      <geometry><box size="0.30 0.10 0.25"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="X" type="prismatic">
    <parent link="carriage"/>
    <child link="cross_slide"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.05" upper="0.20" effort="5000" velocity="0.5"/>
  </joint>

  <link name="turret">
    <visual>
      <origin xyz="0.10 0 0"/>
      <geometry><box size="0.20 0.20 0.20"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="turret_mount" type="fixed">
    <parent link="cross_slide"/>
    <child link="turret"/>
    <origin xyz="0.10 0.20 0"/>
  </joint>

  <link name="tool">
    <visual>
      <origin xyz="0.025 0 0" rpy="0 1.5707963 0"/>
      <geometry><box size="0.02 0.02 0.05"/></geometry>
      <material name="carbide"/>
    </visual>
  </link>
  <joint name="tool_holder" type="fixed">
    <parent link="turret"/>
    <child link="tool"/>
    <origin xyz="-0.05 0 0"/>
  </joint>
</robot>
