<?xml version="1.0"?>
<!-- gecco-bench's ANYmal C: one link per moving body, primitives only.
     Physical parameters (masses, inertias, joint frames, axes, limits, collision primitives) are those
     published by ANYbotics in anymal_c_simple_description (BSD-3-Clause); the fixed helper links
     (shells, drive housings, sensors, hip/thigh/shank shells, foot) are merged into their moving
     parents. Each inertial is the merged one: at the body's centre of mass, in the body frame axes.
     Body frames are the original link frames of base, *_HIP, *_THIGH, *_SHANK (hence the odd rpy).
     *_FOOT: massless frames on the shank carrying the shank tube and the contact sphere (r 0.03).
     See README.md in this folder for how the numbers were derived. -->
<robot name="anymal_c">
  <!-- base: trunk, shells, battery, faces, cameras, lidar, IMU, hatch and the four HAA drives -->
  <link name="base">
    <inertial>
      <origin xyz="-0.0177939431437 -0.000178169613287 0.00850433901565" rpy="0 0 0"/>
      <mass value="26.37317"/>
      <inertia ixx="0.216711743308" ixy="0.00922381130735" ixz="0.0589331887048" iyy="1.78516168862" iyz="-0.000163778017293" izz="1.83369944958"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.58 0.14 0.18"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.2175 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2175 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.2175 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.2175 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.2175 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2175 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.2175 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.145"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 0 0" rpy="0 0 0"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.4695 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.4695 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.4695 -0.07 0" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.4695 0 0" rpy="0 0 -3.14159265359"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 0 0" rpy="0 0 -3.14159265359"/>
      <geometry><box size="0.11 0.14 0.18"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.57079632679 -3.14159265359"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 -0.07 0" rpy="0 1.57079632679 -3.14159265359"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.4695 0.07 0" rpy="0 1.57079632679 -3.14159265359"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.4695 0.07 0" rpy="0 1.57079632679 -3.14159265359"/>
      <geometry><cylinder radius="0.09" length="0.11"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.2488 0.00835 0.05128" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.024 0.024 0.01"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.2488 0.00835 0.05128" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.024 0.024 0.01"/></geometry>
    </visual>
    <collision>
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.364 0 0.1335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.12"/></geometry>
    </visual>
  </link>
  <!-- ===== LF leg (left front) ===== -->
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.2999 0.104 0" rpy="2.61799387799 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-0.72" upper="0.49"/>
  </joint>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.056660625674 -0.0152939688033 -0.00829784316525" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.00329552642971" ixy="-1.03882330587e-05" ixz="0.000107062232734" iyy="0.00504434928769" iyz="-0.000319491810723" izz="0.00572690385104"/>
    </inertial>
    <collision>
      <origin xyz="0.0598999999997 -0.0119598108263 -0.00690500000002" rpy="-3.14159265358 -1.04719755119 -1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0598999999997 -0.0119598108263 -0.00690500000002" rpy="-3.14159265358 -1.04719755119 -1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.0599 -0.0725815890911 -0.0419050000001" rpy="-3.14159265359 0.5235987756 -1.57079632679"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="0.0308147183328 4.64995119156e-05 -0.245695734289" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029563793514" ixy="4.42919017759e-05" ixz="0.00414242595281" iyy="0.0299040493329" iyz="9.44799611879e-05" izz="0.0048610845306"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="0.1003 0 -0.285" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.00546199925253 -0.0612527694504 -0.0806597811087" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.0101611414364" ixy="-5.35713292194e-05" ixz="-2.26604268296e-05" iyy="0.00881037982134" iyz="-0.00181935369481" izz="0.00154978408097"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0200000000003 -0.0574989999999 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0200000000003 -0.0574989999999 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </visual>
  </link>
  <joint name="LF_SHANK_LF_FOOT" type="fixed">
    <parent link="LF_SHANK"/>
    <child link="LF_FOOT"/>
    <origin xyz="0.0130500000004 -0.0879499999999 -0.33797" rpy="0 0 -1.57079632679"/>
  </joint>
  <link name="LF_FOOT">
    <collision>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
  </link>
  <!-- ===== RF leg (right front) ===== -->
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.2999 -0.104 0" rpy="-2.61799387799 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-0.49" upper="0.72"/>
  </joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.0567633225456 0.0152939688033 -0.00829784316525" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.00329552642971" ixy="-1.1005261352e-05" ixz="-0.000109121102842" iyy="0.00504617028808" iyz="0.000319491810724" izz="0.00572872485143"/>
    </inertial>
    <collision>
      <origin xyz="0.0598999999997 0.0119598108263 -0.00690500000002" rpy="3.14159265358 -1.04719755119 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0598999999997 0.0119598108263 -0.00690500000002" rpy="3.14159265358 -1.04719755119 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.0599 0.0725815890911 -0.0419050000001" rpy="3.14159265359 0.5235987756 1.57079632679"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="0.0308147183328 4.64995112039e-05 -0.245695734289" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029563793514" ixy="4.439590178e-05" ixz="0.00414242595281" iyy="0.0299040493329" iyz="0.000114793961099" izz="0.0048610845306"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="0.1003 0 -0.285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.00546199925253 0.0612527694504 -0.0806597811087" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.0101611414364" ixy="5.35713292194e-05" ixz="-2.26604268296e-05" iyy="0.00881037982134" iyz="0.00181935369481" izz="0.00154978408097"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0200000000003 0.0574989999999 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0200000000003 0.0574989999999 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </visual>
  </link>
  <joint name="RF_SHANK_RF_FOOT" type="fixed">
    <parent link="RF_SHANK"/>
    <child link="RF_FOOT"/>
    <origin xyz="0.0130500000004 0.0879499999999 -0.33797" rpy="0 0 1.57079632679"/>
  </joint>
  <link name="RF_FOOT">
    <collision>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
  </link>
  <!-- ===== LH leg (left hind) ===== -->
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.2999 0.104 0" rpy="-2.61799387799 0 3.14159265359"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-0.72" upper="0.49"/>
  </joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="0.0567633225461 0.0152939688033 -0.00829784316525" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.00329552642971" ixy="-1.10052613479e-05" ixz="-0.000109121102842" iyy="0.00504617028808" iyz="0.000319491810723" izz="0.00572872485143"/>
    </inertial>
    <collision>
      <origin xyz="0.0599000000003 0.0119598108262 -0.00690500000002" rpy="-3.14159265358 -1.04719755119 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0599000000003 0.0119598108262 -0.00690500000002" rpy="-3.14159265358 -1.04719755119 1.57079632679"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="0.0599 0.0725815890911 -0.0419050000001" rpy="-3.14159265359 0.5235987756 1.5707963268"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="0.0308147183328 4.64995119156e-05 -0.245695734289" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029563793514" ixy="4.43959017759e-05" ixz="0.00414242595281" iyy="0.0299040493329" iyz="0.000114793961188" izz="0.0048610845306"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 -1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="0.1003 0 -0.285" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="0.00546199925193 0.0612527694504 -0.0806597811087" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.0101611414364" ixy="5.35713292326e-05" ixz="-2.26604268474e-05" iyy="0.00881037982134" iyz="0.00181935369481" izz="0.00154978408097"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0199999999997 0.0574990000001 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0199999999997 0.0574990000001 0" rpy="1.57079632679 0 -1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </visual>
  </link>
  <joint name="LH_SHANK_LH_FOOT" type="fixed">
    <parent link="LH_SHANK"/>
    <child link="LH_FOOT"/>
    <origin xyz="0.0130499999996 0.0879500000001 -0.33797" rpy="0 0 -1.57079632679"/>
  </joint>
  <link name="LH_FOOT">
    <collision>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
  </link>
  <!-- ===== RH leg (right hind) ===== -->
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.2999 -0.104 0" rpy="2.61799387799 0 3.14159265359"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-0.49" upper="0.72"/>
  </joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="0.0566606256744 -0.0152939688033 -0.00829784316525" rpy="0 0 0"/>
      <mass value="2.781"/>
      <inertia ixx="0.00329552642971" ixy="-1.0388233062e-05" ixz="0.000107062232734" iyy="0.0050443492877" iyz="-0.000319491810724" izz="0.00572690385105"/>
    </inertial>
    <collision>
      <origin xyz="0.0599000000003 -0.0119598108263 -0.00690500000002" rpy="3.14159265358 -1.04719755119 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0599000000003 -0.0119598108263 -0.00690500000002" rpy="3.14159265358 -1.04719755119 -1.5707963268"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="0.0599 -0.0725815890911 -0.0419050000001" rpy="3.14159265359 0.5235987756 -1.5707963268"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="0.0308147183328 4.64995112039e-05 -0.245695734289" rpy="0 0 0"/>
      <mass value="3.071"/>
      <inertia ixx="0.029563793514" ixy="4.429190178e-05" ixz="0.00414242595281" iyy="0.0299040493329" iyz="9.44799610993e-05" izz="0.0048610845306"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.04 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.065" length="0.08"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.03 0 -0.1413135" rpy="0 0 1.57079632679"/>
      <geometry><box size="0.075 0.06 0.282627"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0303 0 -0.285" rpy="0 1.57079632679 0"/>
      <geometry><cylinder radius="0.05" length="0.14"/></geometry>
    </visual>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="0.1003 0 -0.285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit effort="80" velocity="7.5" lower="-9.42477796077" upper="9.42477796077"/>
  </joint>
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="0.00546199925193 -0.0612527694504 -0.0806597811087" rpy="0 0 0"/>
      <mass value="0.58842"/>
      <inertia ixx="0.0101611414364" ixy="-5.35713292326e-05" ixz="-2.26604268474e-05" iyy="0.00881037982134" iyz="-0.00181935369481" izz="0.00154978408097"/>
    </inertial>
    <collision>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><cylinder radius="0.06" length="0.04"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.0199999999997 -0.0574990000001 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.0199999999997 -0.0574990000001 0" rpy="1.57079632679 0 1.57079632679"/>
      <geometry><box size="0.114998 0.0675 0.04"/></geometry>
    </visual>
  </link>
  <joint name="RH_SHANK_RH_FOOT" type="fixed">
    <parent link="RH_SHANK"/>
    <child link="RH_FOOT"/>
    <origin xyz="0.0130499999996 -0.0879500000001 -0.33797" rpy="0 0 1.57079632679"/>
  </joint>
  <link name="RH_FOOT">
    <collision>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.168985" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0175" length="0.282504"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
  </link>
</robot>
