<?xml version="1.0"?>
<!--
  Five-axis machining centre, head-table layout: a B swivel head on the Z ram and a C rotary
  table on the X table. X 700 mm, Y 600 mm, Z 300 mm, B -110 .. +110 deg, C 360 deg.
  Workpiece chain: bed -> X (table, prismatic along x) -> C (rotary table, about z)
                   -> workpiece (clamped on C).
  Tool chain:      bed -> Y (cross slide on the gantry, prismatic along y) -> Z (ram, along z)
                   -> B (swivel head, about y) -> spindle -> tool.
  The bed frame is the machine coordinate system (z up). The B axis line is 200 mm below the
  ram end; the pivot length (B axis to tool tip) is 270 mm. At q = 0 every joint frame is
  parallel to the bed frame and the tool tip is 150 mm above the part zero.
-->
<robot name="head_table_5axis">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="paint"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="table"><color rgba="0.35 0.37 0.40 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="part"><color rgba="0.85 0.65 0.30 1"/></material>
  <material name="carbide"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0 0 0.40"/>
      <geometry><box size="2.00 1.40 0.80"/></geometry>
      <material name="cast"/>
    </visual>
    <visual>
      <origin xyz="0 0 1.85"/>
      <geometry><box size="0.30 1.60 0.20"/></geometry>
      <material name="paint"/>
    </visual>
  </link>

  <!-- X: the table slides on the bed; its frame is on the table top (z = 0.85 m). -->
  <link name="table">
    <visual>
      <origin xyz="0 0 -0.025"/>
      <geometry><box size="1.10 0.70 0.05"/></geometry>
      <material name="table"/>
    </visual>
  </link>
  <joint name="X" type="prismatic">
    <parent link="bed"/>
    <child link="table"/>
    <origin xyz="0 0 0.85"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.35" upper="0.35" effort="10000" velocity="0.8"/>
  </joint>

  <!-- C: the rotary table on the X table; its frame is on the C axis, on the table top. -->
  <link name="rotary_table">
    <visual>
      <origin xyz="0 0 -0.025"/>
      <geometry><cylinder radius="0.30" length="0.05"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="C" type="continuous">
    <parent link="table"/>
    <child link="rotary_table"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 0 1"/>
    <limit effort="2000" velocity="6.0"/>
  </joint>

  <link name="workpiece">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><box size="0.20 0.15 0.08"/></geometry>
      <material name="part"/>
    </visual>
  </link>
  <joint name="workpiece_clamp" type="fixed">
    <parent link="rotary_table"/>
    <child link="workpiece"/>
    <origin xyz="0.04 -0.02 0.08"/>
  </joint>

  <!-- Y: the cross slide travels along the gantry beam, 1.6 m above the floor. -->
  <link name="cross_slide">
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><box size="0.40 0.40 0.30"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Y" type="prismatic">
    <parent link="bed"/>
    <child link="cross_slide"/>
    <origin xyz="0 0 1.60"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.30" upper="0.30" effort="10000" velocity="0.8"/>
  </joint>

  <!-- Z: the ram; its frame is on the ram axis at its lower end. -->
  <link name="ram">
    <visual>
      <origin xyz="0 0 0.20"/>
      <geometry><box size="0.22 0.22 0.60"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="Z" type="prismatic">
    <parent link="cross_slide"/>
    <child link="ram"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.30" upper="0.0" effort="10000" velocity="0.8"/>
  </joint>

  <!-- B: the swivel head; its frame is on the B axis line, 200 mm below the ram end. -->
  <link name="swivel_head">
    <visual>
      <origin xyz="0 0 0.08"/>
      <geometry><box size="0.20 0.26 0.26"/></geometry>
      <material name="paint"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.11" length="0.28"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="B" type="revolute">
    <parent link="ram"/>
    <child link="swivel_head"/>
    <origin xyz="0 0 -0.20"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9198622" upper="1.9198622" effort="2000" velocity="1.5"/>
  </joint>

  <link name="spindle">
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="spindle_nose" type="fixed">
    <parent link="swivel_head"/>
    <child link="spindle"/>
    <origin xyz="0 0 -0.15"/>
  </joint>

  <link name="tool">
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.006" length="0.12"/></geometry>
      <material name="carbide"/>
    </visual>
  </link>
  <joint name="tool_holder" type="fixed">
    <parent link="spindle"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.12"/>
  </joint>
</robot>
