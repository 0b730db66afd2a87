<?xml version="1.0"?>
<!-- gecco-bench's Unitree Go2: one link per moving body, primitives only.
     Physical parameters (masses, inertias, joint frames, axes, limits, collision primitives) are those
     Unitree publishes in unitree_ros/robots/go2_description (go2_description.urdf, BSD-3-Clause). The
     fixed helper links are merged into their moving parents: the head's two collision shapes and the
     hip rotors into base, each thigh rotor into its hip, each calf rotor into its thigh, the calf's
     two lower collision cylinders and the foot's 0.04 kg into the calf. Each inertial is the merged
     one: at the body's centre of mass, in the body frame axes.
     *_foot: massless frames on the calf at the published foot frames, carrying the contact sphere
     (r 0.022 at x -0.002). The published calf shapes differ between FL and the other legs
     (r 0.012 / pitch -0.21 against r 0.013 / pitch -0.2); kept as published.
     See README.md in this folder for how the numbers were derived. -->
<robot name="go2">
  <link name="base">
    <inertial>
      <origin xyz="0.0201530638824 0 -0.00510895535101" rpy="0 0 0"/>
      <mass value="7.279"/>
      <inertia ixx="0.0257376189485" ixy="0.00012166" ixz="0.00153423539881" iyy="0.103120953893" iyz="-3.12e-05" izz="0.112809023445"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3762 0.0935 0.114"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.285 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.285 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.293 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.047"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.293 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.047"/></geometry>
    </visual>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <parent link="base"/>
    <child link="FL_hip"/>
    <origin xyz="0.1934 0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.0472" upper="1.0472"/>
  </joint>
  <link name="FL_hip">
    <inertial>
      <origin xyz="-0.00477340286832 0.00169748370274 -9.2816166884e-05" rpy="0 0 0"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="-2.12209933246e-06" ixz="1.0653925502e-06" iyy="0.000998136964786" iyz="-1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
    <collision>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </visual>
  </link>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/>
    <child link="FL_thigh"/>
    <origin xyz="0 0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.5708" upper="3.4907"/>
  </joint>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="-0.00347178082192 -0.0230207493956 -0.0303548751007" rpy="0 0 0"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="0.000835150918034" izz="0.00109914716517"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </visual>
  </link>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/>
    <child link="FL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" velocity="15.7" lower="-2.7227" upper="-0.83776"/>
  </joint>
  <link name="FL_calf">
    <inertial>
      <origin xyz="0.00435010309278 -0.000773969072165 -0.135206185567" rpy="0 0 0"/>
      <mass value="0.194"/>
      <inertia ixx="0.00139458193737" ixy="5.09654020619e-07" ixz="1.47595876289e-07" iyy="0.00141550529518" iyz="1.13139587629e-05" izz="4.34837273918e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.008 0 -0.06" rpy="0 -0.21 0"/>
      <geometry><cylinder radius="0.012" length="0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.008 0 -0.06" rpy="0 -0.21 0"/>
      <geometry><cylinder radius="0.012" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </visual>
  </link>
  <joint name="FL_foot_joint" type="fixed">
    <parent link="FL_calf"/>
    <child link="FL_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="FL_foot">
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </visual>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <parent link="base"/>
    <child link="FR_hip"/>
    <origin xyz="0.1934 -0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.0472" upper="1.0472"/>
  </joint>
  <link name="FR_hip">
    <inertial>
      <origin xyz="-0.00477340286832 -0.00169748370274 -9.2816166884e-05" rpy="0 0 0"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="2.12209933246e-06" ixz="1.0653925502e-06" iyy="0.000998136964786" iyz="1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </visual>
  </link>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/>
    <child link="FR_thigh"/>
    <origin xyz="0 -0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.5708" upper="3.4907"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="-0.00347178082192 0.0230207493956 -0.0303548751007" rpy="0 0 0"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="-9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="-0.000835150918034" izz="0.00109914716517"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </visual>
  </link>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/>
    <child link="FR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" velocity="15.7" lower="-2.7227" upper="-0.83776"/>
  </joint>
  <link name="FR_calf">
    <inertial>
      <origin xyz="0.00435010309278 0.000773969072165 -0.135206185567" rpy="0 0 0"/>
      <mass value="0.194"/>
      <inertia ixx="0.00139458193737" ixy="-5.09654020619e-07" ixz="1.47595876289e-07" iyy="0.00141550529518" iyz="-1.13139587629e-05" izz="4.34837273918e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </visual>
  </link>
  <joint name="FR_foot_joint" type="fixed">
    <parent link="FR_calf"/>
    <child link="FR_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="FR_foot">
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </visual>
  </link>
  <joint name="RL_hip_joint" type="revolute">
    <parent link="base"/>
    <child link="RL_hip"/>
    <origin xyz="-0.1934 0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.0472" upper="1.0472"/>
  </joint>
  <link name="RL_hip">
    <inertial>
      <origin xyz="0.00477340286832 0.00169748370274 -9.2816166884e-05" rpy="0 0 0"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="2.12209933246e-06" ixz="-1.0653925502e-06" iyy="0.000998136964786" iyz="-1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
    <collision>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </visual>
  </link>
  <joint name="RL_thigh_joint" type="revolute">
    <parent link="RL_hip"/>
    <child link="RL_thigh"/>
    <origin xyz="0 0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.5236" upper="4.5379"/>
  </joint>
  <link name="RL_thigh">
    <inertial>
      <origin xyz="-0.00347178082192 -0.0230207493956 -0.0303548751007" rpy="0 0 0"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="0.000835150918034" izz="0.00109914716517"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </visual>
  </link>
  <joint name="RL_calf_joint" type="revolute">
    <parent link="RL_thigh"/>
    <child link="RL_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" velocity="15.7" lower="-2.7227" upper="-0.83776"/>
  </joint>
  <link name="RL_calf">
    <inertial>
      <origin xyz="0.00435010309278 -0.000773969072165 -0.135206185567" rpy="0 0 0"/>
      <mass value="0.194"/>
      <inertia ixx="0.00139458193737" ixy="5.09654020619e-07" ixz="1.47595876289e-07" iyy="0.00141550529518" iyz="1.13139587629e-05" izz="4.34837273918e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </visual>
  </link>
  <joint name="RL_foot_joint" type="fixed">
    <parent link="RL_calf"/>
    <child link="RL_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="RL_foot">
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </visual>
  </link>
  <joint name="RR_hip_joint" type="revolute">
    <parent link="base"/>
    <child link="RR_hip"/>
    <origin xyz="-0.1934 -0.0465 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="23.7" velocity="30.1" lower="-1.0472" upper="1.0472"/>
  </joint>
  <link name="RR_hip">
    <inertial>
      <origin xyz="0.00477340286832 -0.00169748370274 -9.2816166884e-05" rpy="0 0 0"/>
      <mass value="0.767"/>
      <inertia ixx="0.000539991517811" ixy="-2.12209933246e-06" ixz="-1.0653925502e-06" iyy="0.000998136964786" iyz="1.4027352648e-06" izz="0.000658284747862"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 -0.08 0" rpy="1.57079632679 0 0"/>
      <geometry><cylinder radius="0.046" length="0.04"/></geometry>
    </visual>
  </link>
  <joint name="RR_thigh_joint" type="revolute">
    <parent link="RR_hip"/>
    <child link="RR_thigh"/>
    <origin xyz="0 -0.0955 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="23.7" velocity="30.1" lower="-0.5236" upper="4.5379"/>
  </joint>
  <link name="RR_thigh">
    <inertial>
      <origin xyz="-0.00347178082192 0.0230207493956 -0.0303548751007" rpy="0 0 0"/>
      <mass value="1.241"/>
      <inertia ixx="0.00599633334121" ixy="-9.03053343562e-05" ixz="-0.000299103923726" iyy="0.00600133940997" iyz="-0.000835150918034" izz="0.00109914716517"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 -0.1065" rpy="0 1.57079632679 0"/>
      <geometry><box size="0.213 0.0245 0.034"/></geometry>
    </visual>
  </link>
  <joint name="RR_calf_joint" type="revolute">
    <parent link="RR_thigh"/>
    <child link="RR_calf"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="45.43" velocity="15.7" lower="-2.7227" upper="-0.83776"/>
  </joint>
  <link name="RR_calf">
    <inertial>
      <origin xyz="0.00435010309278 0.000773969072165 -0.135206185567" rpy="0 0 0"/>
      <mass value="0.194"/>
      <inertia ixx="0.00139458193737" ixy="-5.09654020619e-07" ixz="1.47595876289e-07" iyy="0.00141550529518" iyz="-1.13139587629e-05" izz="4.34837273918e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.01 0 -0.06" rpy="0 -0.2 0"/>
      <geometry><cylinder radius="0.013" length="0.12"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.02 0 -0.148" rpy="0 0.05 0"/>
      <geometry><cylinder radius="0.011" length="0.065"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.00801333062522 0 -0.187450218723" rpy="0 0.53 0"/>
      <geometry><cylinder radius="0.0155" length="0.03"/></geometry>
    </visual>
  </link>
  <joint name="RR_foot_joint" type="fixed">
    <parent link="RR_calf"/>
    <child link="RR_foot"/>
    <origin xyz="0 0 -0.213" rpy="0 0 0"/>
  </joint>
  <link name="RR_foot">
    <collision>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.002 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.022"/></geometry>
    </visual>
  </link>
</robot>
