<!--
  hqpctl quadruped: our own 13.68 kg quadruped, 4 legs x (hip abduction, hip flexion, knee).
  One source of truth for both the controller (core/model/robots/quadruped.h is generated from
  this file by mjcf2model) and the MuJoCo simulation.

  Geometry: hips at x = +-0.22 m, y = +-0.08 m in the trunk frame; abduction axis x; the thigh
  sits 0.08 m further out (feet at y = +-0.16 m); thigh and calf 0.20 m each, knee points back;
  sphere feet r = 0.02 m. "stand": base 0.30 m, feet under the hips (hip 0.7954, knee -1.5908).
  "crouch": base 0.20 m, feet under the hips (hip 1.1040, knee -2.2081).
  Right legs mirror the left ones (com y and the xy, yz products of inertia flip sign).
  Masses: trunk 7.0, per leg hip 0.55 + thigh 0.90 + calf(with foot) 0.22 = 1.67; total 13.68 kg.

  Drives: AK80-6-class (6:1 planetary, ~12 N m peak at the output). Actuators are ideal joint
  torque sources (gear 1, ctrl in N m): abduction and hip flexion +-12 N m; the knee has an
  extra 1.5:1 belt, so +-18 N m. Armature = reflected rotor inertia, ~6e-5 kg m^2 x 6^2
  = 0.0022 kg m^2 at hip/abduction, x 1.5^2 more at the knee = 0.005 kg m^2 (an estimate, not a
  datasheet value). Joint damping 0.02 N m s/rad (small: bearing/gear losses).

  Contacts: only the feet and the trunk collide, and only with the floor (contype/conaffinity).
  solref="0.004 1" solimp="0.95 0.99 0.001" keeps foot sinking at ~0.3 mm (notes/mujoco-2.2.2.md).

  Frames for the controller are sites: group 3 = contact frames (the feet, sphere centres),
  group 4 = other named frames (knees, IMU).
-->
<mujoco model="hqpctl_quadruped">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001"/>
  <size nconmax="64" njmax="256"/>

  <default>
    <geom contype="0" conaffinity="0" solref="0.004 1" solimp="0.95 0.99 0.001" friction="0.8 0.02 0.01"/>
    <joint type="hinge" limited="true" damping="0.02" armature="0.0022"/>
    <default class="visual">
      <geom group="1" rgba="0.6 0.6 0.65 1"/>
    </default>
    <default class="foot">
      <geom type="sphere" size="0.02" contype="1" conaffinity="0" condim="3" rgba="0.1 0.1 0.1 1"/>
    </default>
    <default class="abduction">
      <joint axis="1 0 0" range="-0.8 0.8"/>
    </default>
    <default class="flexion">
      <joint axis="0 1 0" range="-1.6 3.0"/>
    </default>
    <default class="knee">
      <joint axis="0 1 0" range="-2.7 -0.5" armature="0.005"/>
    </default>
    <default class="contact_frame">
      <site group="3" size="0.01" rgba="1 0 0 1"/>
    </default>
    <default class="frame">
      <site group="4" size="0.01" rgba="0 0 1 1"/>
    </default>
    <default class="hip_drive">
      <motor gear="1" ctrllimited="true" ctrlrange="-12 12"/>
    </default>
    <default class="knee_drive">
      <motor gear="1" ctrllimited="true" ctrlrange="-18 18"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="1" rgba="0.8 0.8 0.8 1"/>
    <light pos="0 0 3" dir="0 0 -1"/>
    <body name="trunk" pos="0 0 0.3">
      <freejoint name="root"/>
      <inertial pos="0.01 0 0.005" mass="7.0" fullinertia="0.0541 0.1542 0.1916 0.0005 0.001 0.0002"/>
      <geom name="trunk" type="box" size="0.25 0.14 0.06" contype="1" conaffinity="0" rgba="0.3 0.4 0.6 1"/>
      <site name="imu" class="frame" pos="0 0 0"/>
      <body name="FL_hip" pos="0.22 0.08 0">
        <inertial pos="-0.01 0.03 0" mass="0.55" diaginertia="0.0004 0.0005 0.0004"/>
        <joint name="FL_hip_abd" class="abduction"/>
        <geom class="visual" type="cylinder" size="0.045 0.03" quat="0.7071068 0.7071068 0 0" pos="0 0.03 0"/>
        <body name="FL_thigh" pos="0 0.08 0">
          <inertial pos="0 -0.01 -0.04" mass="0.9" fullinertia="0.0045 0.0046 0.0006 0.00001 0.0002 0.00003"/>
          <joint name="FL_hip_flex" class="flexion"/>
          <geom class="visual" type="capsule" size="0.022" fromto="0 0 0 0 0 -0.2"/>
          <body name="FL_calf" pos="0 0 -0.2">
            <inertial pos="0 0 -0.09" mass="0.22" diaginertia="0.0012 0.0012 0.00005"/>
            <joint name="FL_knee" class="knee"/>
            <geom class="visual" type="capsule" size="0.014" fromto="0 0 0 0 0 -0.2"/>
            <geom name="FL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FL_foot" class="contact_frame" pos="0 0 -0.2"/>
            <site name="FL_knee" class="frame" pos="0 0 0"/>
          </body>
        </body>
      </body>
      <body name="FR_hip" pos="0.22 -0.08 0">
        <inertial pos="-0.01 -0.03 0" mass="0.55" diaginertia="0.0004 0.0005 0.0004"/>
        <joint name="FR_hip_abd" class="abduction"/>
        <geom class="visual" type="cylinder" size="0.045 0.03" quat="0.7071068 0.7071068 0 0" pos="0 -0.03 0"/>
        <body name="FR_thigh" pos="0 -0.08 0">
          <inertial pos="0 0.01 -0.04" mass="0.9" fullinertia="0.0045 0.0046 0.0006 -0.00001 0.0002 -0.00003"/>
          <joint name="FR_hip_flex" class="flexion"/>
          <geom class="visual" type="capsule" size="0.022" fromto="0 0 0 0 0 -0.2"/>
          <body name="FR_calf" pos="0 0 -0.2">
            <inertial pos="0 0 -0.09" mass="0.22" diaginertia="0.0012 0.0012 0.00005"/>
            <joint name="FR_knee" class="knee"/>
            <geom class="visual" type="capsule" size="0.014" fromto="0 0 0 0 0 -0.2"/>
            <geom name="FR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="FR_foot" class="contact_frame" pos="0 0 -0.2"/>
            <site name="FR_knee" class="frame" pos="0 0 0"/>
          </body>
        </body>
      </body>
      <body name="RL_hip" pos="-0.22 0.08 0">
        <inertial pos="0.01 0.03 0" mass="0.55" diaginertia="0.0004 0.0005 0.0004"/>
        <joint name="RL_hip_abd" class="abduction"/>
        <geom class="visual" type="cylinder" size="0.045 0.03" quat="0.7071068 0.7071068 0 0" pos="0 0.03 0"/>
        <body name="RL_thigh" pos="0 0.08 0">
          <inertial pos="0 -0.01 -0.04" mass="0.9" fullinertia="0.0045 0.0046 0.0006 0.00001 0.0002 0.00003"/>
          <joint name="RL_hip_flex" class="flexion"/>
          <geom class="visual" type="capsule" size="0.022" fromto="0 0 0 0 0 -0.2"/>
          <body name="RL_calf" pos="0 0 -0.2">
            <inertial pos="0 0 -0.09" mass="0.22" diaginertia="0.0012 0.0012 0.00005"/>
            <joint name="RL_knee" class="knee"/>
            <geom class="visual" type="capsule" size="0.014" fromto="0 0 0 0 0 -0.2"/>
            <geom name="RL_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RL_foot" class="contact_frame" pos="0 0 -0.2"/>
            <site name="RL_knee" class="frame" pos="0 0 0"/>
          </body>
        </body>
      </body>
      <body name="RR_hip" pos="-0.22 -0.08 0">
        <inertial pos="0.01 -0.03 0" mass="0.55" diaginertia="0.0004 0.0005 0.0004"/>
        <joint name="RR_hip_abd" class="abduction"/>
        <geom class="visual" type="cylinder" size="0.045 0.03" quat="0.7071068 0.7071068 0 0" pos="0 -0.03 0"/>
        <body name="RR_thigh" pos="0 -0.08 0">
          <inertial pos="0 0.01 -0.04" mass="0.9" fullinertia="0.0045 0.0046 0.0006 -0.00001 0.0002 -0.00003"/>
          <joint name="RR_hip_flex" class="flexion"/>
          <geom class="visual" type="capsule" size="0.022" fromto="0 0 0 0 0 -0.2"/>
          <body name="RR_calf" pos="0 0 -0.2">
            <inertial pos="0 0 -0.09" mass="0.22" diaginertia="0.0012 0.0012 0.00005"/>
            <joint name="RR_knee" class="knee"/>
            <geom class="visual" type="capsule" size="0.014" fromto="0 0 0 0 0 -0.2"/>
            <geom name="RR_foot" class="foot" pos="0 0 -0.2"/>
            <site name="RR_foot" class="contact_frame" pos="0 0 -0.2"/>
            <site name="RR_knee" class="frame" pos="0 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="FL_hip_abd" joint="FL_hip_abd" class="hip_drive"/>
    <motor name="FL_hip_flex" joint="FL_hip_flex" class="hip_drive"/>
    <motor name="FL_knee" joint="FL_knee" class="knee_drive"/>
    <motor name="FR_hip_abd" joint="FR_hip_abd" class="hip_drive"/>
    <motor name="FR_hip_flex" joint="FR_hip_flex" class="hip_drive"/>
    <motor name="FR_knee" joint="FR_knee" class="knee_drive"/>
    <motor name="RL_hip_abd" joint="RL_hip_abd" class="hip_drive"/>
    <motor name="RL_hip_flex" joint="RL_hip_flex" class="hip_drive"/>
    <motor name="RL_knee" joint="RL_knee" class="knee_drive"/>
    <motor name="RR_hip_abd" joint="RR_hip_abd" class="hip_drive"/>
    <motor name="RR_hip_flex" joint="RR_hip_flex" class="hip_drive"/>
    <motor name="RR_knee" joint="RR_knee" class="knee_drive"/>
  </actuator>

  <keyframe>
    <key name="stand" qpos="0 0 0.3 1 0 0 0 0 0.7953988 -1.5907977 0 0.7953988 -1.5907977 0 0.7953988 -1.5907977 0 0.7953988 -1.5907977"/>
    <key name="crouch" qpos="0 0 0.2 1 0 0 0 0 1.1040310 -2.2080620 0 1.1040310 -2.2080620 0 1.1040310 -2.2080620 0 1.1040310 -2.2080620"/>
  </keyframe>
</mujoco>
