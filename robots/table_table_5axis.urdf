<?xml version="1.0"?>
<!--
  Five-axis vertical machining centre, table-table (trunnion) layout, like a DMU 50 class
  machine: X 500 mm, Y 450 mm, Z 400 mm, A -120 .. +30 deg, C 360 deg (continuous).
  Workpiece chain: bed -> Y (saddle, prismatic along y) -> A (trunnion, tilts about x)
                   -> C (rotary table, about z of the trunnion) -> workpiece (clamped on C).
  Tool chain:      bed -> X (column, prismatic along x) -> Z (headstock, prismatic along z)
                   -> spindle -> tool (the tool tip, 150 mm below the spindle nose).
  The bed frame is the machine coordinate system (z up, origin on the floor under the table).
  The A axis line is 1.05 m above the floor; the C table top is 100 mm below it. At q = 0
  every joint frame is parallel to the bed frame and the tool tip is 290 mm above the part zero.
-->
<robot name="table_table_5axis">
  <material name="cast"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="paint"><color rgba="0.90 0.90 0.88 1"/></material>
  <material name="table"><color rgba="0.35 0.37 0.40 1"/></material>
  <material name="steel"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="part"><color rgba="0.85 0.65 0.30 1"/></material>
  <material name="carbide"><color rgba="0.25 0.25 0.28 1"/></material>

  <link name="bed">
    <visual>
      <origin xyz="0 -0.20 0.40"/>
      <geometry><box size="1.80 1.90 0.80"/></geometry>
      <material name="cast"/>
    </visual>
  </link>

  <!-- Y: the saddle slides on the bed and carries the trunnion. -->
  <link name="saddle">
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><box size="1.00 0.70 0.10"/></geometry>
      <material name="table"/>
    </visual>
  </link>
  <joint name="Y" type="prismatic">
    <parent link="bed"/>
    <child link="saddle"/>
    <origin xyz="0 0 0.80"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.225" upper="0.225" effort="10000" velocity="0.8"/>
  </joint>

  <!-- A: the trunnion cradle; its frame is on the A axis line, 250 mm above the saddle. -->
  <link name="trunnion">
    <visual>
      <origin xyz="0 0 -0.16"/>
      <geometry><box size="0.80 0.50 0.06"/></geometry>
      <material name="paint"/>
    </visual>
    <visual>
      <origin xyz="0.43 0 -0.06" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.12" length="0.06"/></geometry>
      <material name="paint"/>
    </visual>
    <visual>
      <origin xyz="-0.43 0 -0.06" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.12" length="0.06"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="A" type="revolute">
    <parent link="saddle"/>
    <child link="trunnion"/>
    <origin xyz="0 0 0.25"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.0943951" upper="0.5235988" effort="3000" velocity="1.5"/>
  </joint>

  <!-- C: the rotary table; its frame is on the table top, on the C axis line. -->
  <link name="rotary_table">
    <visual>
      <origin xyz="0 0 -0.025"/>
      <geometry><cylinder radius="0.25" length="0.05"/></geometry>
      <material name="table"/>
    </visual>
  </link>
  <joint name="C" type="continuous">
    <parent link="trunnion"/>
    <child link="rotary_table"/>
    <origin xyz="0 0 -0.10"/>
    <axis xyz="0 0 1"/>
    <limit effort="2000" velocity="6.0"/>
  </joint>

  <!-- The part zero: on the top of a 60 mm block, off the C axis. -->
  <link name="workpiece">
    <visual>
      <origin xyz="0 0 -0.03"/>
      <geometry><box size="0.16 0.12 0.06"/></geometry>
      <material name="part"/>
    </visual>
  </link>
  <joint name="workpiece_clamp" type="fixed">
    <parent link="rotary_table"/>
    <child link="workpiece"/>
    <origin xyz="0.05 0.03 0.06"/>
  </joint>

  <!-- X: the column travels on the bed behind the table. -->
  <link name="column">
    <visual>
      <origin xyz="0 -0.75 0.60"/>
      <geometry><box size="0.60 0.50 1.20"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="X" type="prismatic">
    <parent link="bed"/>
    <child link="column"/>
    <origin xyz="0 0 0.80"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.25" upper="0.25" effort="10000" velocity="0.8"/>
  </joint>

  <!-- Z: the headstock on the column front; its frame is on the spindle axis. -->
  <link name="headstock">
    <visual>
      <origin xyz="0 -0.30 0.20"/>
      <geometry><box size="0.36 0.70 0.50"/></geometry>
      <material name="paint"/>
    </visual>
  </link>
  <joint name="Z" type="prismatic">
    <parent link="column"/>
    <child link="headstock"/>
    <origin xyz="0 0 0.75"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.40" upper="0.0" effort="10000" velocity="0.8"/>
  </joint>

  <link name="spindle">
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.06" length="0.10"/></geometry>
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
      <origin xyz="0 0 0.075"/>
      <geometry><cylinder radius="0.006" length="0.15"/></geometry>
      <material name="carbide"/>
    </visual>
  </link>
  <joint name="tool_holder" type="fixed">
    <parent link="spindle"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.15"/>
  </joint>
</robot>
