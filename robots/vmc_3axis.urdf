<?xml version="1.0"?>
<!--
  Three-axis vertical machining centre (C-frame layout, 800 x 500 x 500 mm travel).
  Workpiece chain: bed -> X (table, prismatic along x) -> workpiece (a block clamped on the table).
  Tool chain:      bed -> Y (column, prismatic along y) -> Z (headstock, prismatic along z)
                   -> spindle -> tool (the tool tip, 200 mm below the spindle nose).
  The bed frame is the machine coordinate system, its origin on the floor under the table centre.
  At q = 0 the tool tip is 50 mm above the workpiece top, over the table centre.
-->
<robot name="vmc_3axis">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="table"><color rgba="0.35 0.37 0.40 1"/></material>
  <material name="paint"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="part"><color rgba="0.85 0.65 0.30 1"/></material>
  <material name="carbide"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0 -0.30 0.40"/>
      <geometry><box size="1.60 1.80 0.80"/></geometry>
      <material name="cast"/>
    </visual>
  </link>

  <!-- X: the table slides on the bed; its top is at z = 0.90 m. -->
  <link name="table">
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><box size="1.00 0.50 0.10"/></geometry>
      <material name="table"/>
    </visual>
  </link>
  <joint name="X" type="prismatic">
    <parent link="bed"/>
    <child link="table"/>
    <origin xyz="0 0 0.90"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.40" upper="0.40" effort="8000" velocity="0.6"/>
  </joint>

  <link name="workpiece">
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><box size="0.30 0.20 0.10"/></geometry>
      <material name="part"/>
    </visual>
  </link>
  <joint name="workpiece_clamp" type="fixed">
    <parent link="table"/>
    <child link="workpiece"/>
    <origin xyz="0 0 0.10"/>
  </joint>

  <!-- Y: the column travels on the bed behind the table. -->
  <link name="column">
    <visual>
      <origin xyz="0 -0.75 0.55"/>
      <geometry><box size="0.60 0.50 1.50"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Y" type="prismatic">
    <parent link="bed"/>
    <child link="column"/>
    <origin xyz="0 0 0.80"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.25" upper="0.25" effort="8000" velocity="0.6"/>
  </joint>

  <!-- Z: the headstock slides down the column front; its frame is on the spindle axis. -->
  <link name="headstock">
    <visual>
      <origin xyz="0 -0.30 0.15"/>
      <geometry><box size="0.40 0.70 0.45"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Z" type="prismatic">
    <parent link="column"/>
    <child link="headstock"/>
    <origin xyz="0 0 0.55"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0" upper="0.50" effort="8000" velocity="0.6"/>
  </joint>

  <link name="spindle">
    <visual>
      <origin xyz="0 0 -0.06"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="spindle_nose" type="fixed">
    <parent link="headstock"/>
    <child link="spindle"/>
    <origin xyz="0 0 -0.10"/>
  </joint>

  <link name="tool">
    <visual>
      <origin xyz="0 0 0.10"/>
      <geometry><cylinder radius="0.008" length="0.20"/></geometry>
      <material name="carbide"/>
    </visual>
  </link>
  <joint name="tool_holder" type="fixed">
    <parent link="spindle"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.20"/>
  </joint>
</robot>
