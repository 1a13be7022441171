<?xml version="1.0"?>
<!--
  Horizontal machining centre with a B rotary table (four axes), 500 mm pallet class:
  X 730 mm, Y 730 mm, Z 800 mm, B 360 deg (continuous, an indexing and contouring table).
  The bed frame is the machine coordinate system as ISO 841 sets it for a horizontal machine:
  z along the spindle axis (horizontal, +z from the table towards the spindle), y vertical
  (up), x horizontal. (So in a z-up viewer the machine lies on its back.)
  Workpiece chain: bed -> Z (table saddle, prismatic along z) -> B (rotary table, about y)
                   -> pallet -> workpiece (the part zero on a fixture on the pallet).
  Tool chain:      bed -> X (column, prismatic along x) -> Y (headstock, prismatic along y)
                   -> spindle -> tool (the tool tip, on the spindle axis, pointing to -z).
  At q = 0 every joint frame is parallel to the bed frame; the tool tip is 450 mm from the
  part zero along z.
-->
<robot name="hmc_4axis">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="paint"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="table"><color rgba="0.35 0.37 0.40 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="part"><color rgba="0.85 0.65 0.30 1"/></material>
  <material name="carbide"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0 0.35 0.40"/>
      <geometry><box size="1.60 0.70 2.60"/></geometry>
      <material name="cast"/>
    </visual>
  </link>

  <!-- Z: the table saddle slides on the bed towards the spindle; frame on its top, y = 0.9 m. -->
  <link name="saddle">
    <visual>
      <origin xyz="0 -0.05 0"/>
      <geometry><box size="0.80 0.10 0.80"/></geometry>
      <material name="table"/>
    </visual>
  </link>
  <joint name="Z" type="prismatic">
    <parent link="bed"/>
    <child link="saddle"/>
    <origin xyz="0 0.90 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.40" upper="0.40" effort="12000" velocity="1.0"/>
  </joint>

  <!-- B: the rotary table about the vertical axis; frame on the table top on the B axis. -->
  <link name="rotary_table">
    <visual>
      <origin xyz="0 -0.04 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.30" length="0.08"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="B" type="continuous">
    <parent link="saddle"/>
    <child link="rotary_table"/>
    <origin xyz="0 0.08 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="3000" velocity="3.0"/>
  </joint>

  <link name="pallet">
    <visual>
      <origin xyz="0 -0.02 0"/>
      <geometry><box size="0.50 0.04 0.50"/></geometry>
      <material name="table"/>
    </visual>
    <visual>
      <origin xyz="0 0.20 0"/>
      <geometry><box size="0.30 0.40 0.30"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="pallet_clamp" type="fixed">
    <parent link="rotary_table"/>
    <child link="pallet"/>
    <origin xyz="0 0.04 0"/>
  </joint>

  <!-- The part zero on the spindle-side face of the fixture, 300 mm above the pallet. -->
  <link name="workpiece">
    <visual>
      <origin xyz="0 0 -0.04"/>
      <geometry><box size="0.20 0.20 0.08"/></geometry>
      <material name="part"/>
    </visual>
  </link>
  <joint name="workpiece_clamp" type="fixed">
    <parent link="pallet"/>
    <child link="workpiece"/>
    <origin xyz="0.02 0.30 0.23"/>
  </joint>

  <!-- X: the column travels across the bed at the spindle end. -->
  <link name="column">
    <visual>
      <origin xyz="0 0.75 0.30"/>
      <geometry><box size="0.70 1.50 0.60"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="X" type="prismatic">
    <parent link="bed"/>
    <child link="column"/>
    <origin xyz="0 0 1.20"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.365" upper="0.365" effort="12000" velocity="1.0"/>
  </joint>

  <!-- Y: the headstock moves up and down the column; frame on the spindle axis. -->
  <link name="headstock">
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><box size="0.40 0.40 0.50"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Y" type="prismatic">
    <parent link="column"/>
    <child link="headstock"/>
    <origin xyz="0 1.22 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.365" upper="0.365" effort="12000" velocity="1.0"/>
  </joint>

  <link name="spindle">
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="spindle_nose" type="fixed">
    <parent link="headstock"/>
    <child link="spindle"/>
    <origin xyz="0 0 -0.15"/>
  </joint>

  <link name="tool">
    <visual>
      <origin xyz="0 0 0.09"/>
      <geometry><cylinder radius="0.008" length="0.18"/></geometry>
      <material name="carbide"/>
    </visual>
  </link>
  <joint name="tool_holder" type="fixed">
    <parent link="spindle"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.37"/>
  </joint>
</robot>
