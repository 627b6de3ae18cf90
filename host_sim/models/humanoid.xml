<!--
  hqpctl humanoid: a TORO-like humanoid of our own (Henze et al.'s TORO: 1.74 m, 76.4 kg),
  25 actuated joints: 6 per leg (hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll),
  1 waist yaw, 6 per arm (shoulder pitch, roll, yaw, elbow, forearm yaw, wrist pitch); the head
  is welded to the torso (a fixed node). nq = 32, nv = 31.

  Size: straight legs put the pelvis origin at 1.00 m (hip 0.06 below it, thigh and shank
  0.42 m each, ankle 0.10 m above the sole); shoulders at 1.45 m, top of the head at ~1.75 m.
  Masses [kg]: pelvis 12.0, torso 15.2, head 4.0, per leg hip 2.0 + thigh 8.0 + shank 4.0 +
  foot 1.7, per arm shoulder 2.0 + upper arm 2.5 + forearm 1.5 + hand 0.9; total 76.4 kg.
  Bodies with two joints (hip yaw+roll, ankle pitch+roll, shoulder pitch+roll, forearm yaw +
  wrist pitch) become two tree nodes in core/model (the first massless).

  Drives: ideal joint torque sources (gear 1, ctrl in N m): hip yaw/roll 150, hip pitch and
  knee 200, ankles 100, waist 150, shoulder pitch/roll 100, shoulder yaw and elbow 60,
  forearm/wrist 20 N m. Armature: harmonic-drive class reflected rotor inertia (100:1 ratio,
  ~1e-5 kg m^2 rotor) ~0.1 kg m^2 at legs and waist, 0.05 at arms, 0.01 at the wrist (estimates).
  Joint damping 0.1 N m s/rad (0.02 at the wrist).

  Contacts: flat rectangular feet (0.22 x 0.11 m soles), knee pads on the shank fronts, box
  hands; pelvis, torso and head also collide with the floor; no self-collision.
  solref="0.004 1" solimp="0.95 0.99 0.001" as for the quadruped (notes/mujoco-2.2.2.md).

  Frames (sites): group 3 = contact frames: l/r_sole (sole centre, z up), l/r_knee_pad (pad
  face, z pointing forward out of the pad), l/r_hand (palm bottom, z pointing down out of the
  hand); group 4 = other named frames: the four sole corners per foot, imu, head.
-->
<mujoco model="hqpctl_humanoid">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001"/>
  <size nconmax="128" njmax="512"/>

  <default>
    <geom contype="0" conaffinity="0" solref="0.004 1" solimp="0.95 0.99 0.001" friction="0.8 0.02 0.01"/>
    <joint type="hinge" limited="true"/>
    <motor gear="1" ctrllimited="true"/>
    <default class="visual">
      <geom group="1" rgba="0.7 0.7 0.75 1"/>
    </default>
    <default class="sole">
      <geom contype="1" conaffinity="0" condim="3" rgba="0.15 0.15 0.15 1"/>
    </default>
    <default class="pad">
      <geom contype="1" conaffinity="0" condim="3" rgba="0.2 0.2 0.3 1"/>
    </default>
    <default class="body_collision">
      <geom contype="1" conaffinity="0" condim="3" rgba="0.4 0.5 0.7 1"/>
    </default>
    <default class="leg">
      <joint armature="0.1" damping="0.1"/>
    </default>
    <default class="ankle">
      <joint armature="0.1" damping="0.1"/>
    </default>
    <default class="arm">
      <joint armature="0.05" damping="0.1"/>
    </default>
    <default class="wrist">
      <joint armature="0.01" damping="0.02"/>
    </default>
    <default class="contact_frame">
      <site group="3" size="0.01" rgba="1 0 0 1"/>
    </default>
    <default class="frame">
      <site group="4" size="0.01" rgba="0 0 1 1"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" contype="1" conaffinity="1" rgba="0.8 0.8 0.8 1"/>
    <light pos="0 0 4" dir="0 0 -1"/>
    <body name="pelvis" pos="0 0 0.990568">
      <freejoint name="root"/>
      <inertial pos="-0.01 0 0.02" mass="12.0" fullinertia="0.1125 0.085 0.1525 0 0.001 0"/>
      <geom name="pelvis" class="body_collision" type="box" size="0.1 0.14 0.07"/>
      <site name="imu" class="frame" pos="0 0 0"/>
      <body name="l_hip" pos="0 0.09 -0.06">
        <inertial pos="0 0 -0.02" mass="2.0" diaginertia="0.004 0.004 0.004"/>
        <joint name="l_hip_yaw" axis="0 0 1" range="-0.8 0.8" class="leg"/>
        <joint name="l_hip_roll" axis="1 0 0" range="-0.5 0.8" class="leg"/>
        <geom class="visual" type="sphere" size="0.06"/>
        <body name="l_thigh" pos="0 0 0">
          <inertial pos="0.005 0.01 -0.18" mass="8.0" fullinertia="0.1274 0.1274 0.0196 0 0.002 0"/>
          <joint name="l_hip_pitch" axis="0 1 0" range="-2.2 0.6" class="leg"/>
          <geom class="visual" type="capsule" size="0.065" fromto="0 0 -0.03 0 0 -0.39"/>
          <body name="l_shank" pos="0 0 -0.42">
            <inertial pos="0 0 -0.17" mass="4.0" diaginertia="0.0613 0.0613 0.005"/>
            <joint name="l_knee" axis="0 1 0" range="0 2.4" class="leg"/>
            <geom class="visual" type="capsule" size="0.05" fromto="0 0 -0.03 0 0 -0.39"/>
            <geom name="l_knee_pad" class="pad" type="box" size="0.03 0.05 0.04" pos="0.07 0 -0.03"/>
            <site name="l_knee_pad" class="contact_frame" pos="0.1 0 -0.03" quat="0.7071068 0 0.7071068 0"/>
            <body name="l_foot" pos="0 0 -0.42">
              <inertial pos="0.03 0 -0.06" mass="1.7" diaginertia="0.00222 0.00737 0.00857"/>
              <joint name="l_ankle_pitch" axis="0 1 0" range="-0.8 0.8" class="ankle"/>
              <joint name="l_ankle_roll" axis="1 0 0" range="-0.5 0.5" class="ankle"/>
              <geom name="l_sole" class="sole" type="box" size="0.11 0.055 0.01" pos="0.04 0 -0.09"/>
              <site name="l_sole" class="contact_frame" pos="0.04 0 -0.1"/>
              <site name="l_sole_toe_left" class="frame" pos="0.15 0.055 -0.1"/>
              <site name="l_sole_toe_right" class="frame" pos="0.15 -0.055 -0.1"/>
              <site name="l_sole_heel_left" class="frame" pos="-0.07 0.055 -0.1"/>
              <site name="l_sole_heel_right" class="frame" pos="-0.07 -0.055 -0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="r_hip" pos="0 -0.09 -0.06">
        <inertial pos="0 0 -0.02" mass="2.0" diaginertia="0.004 0.004 0.004"/>
        <joint name="r_hip_yaw" axis="0 0 1" range="-0.8 0.8" class="leg"/>
        <joint name="r_hip_roll" axis="1 0 0" range="-0.8 0.5" class="leg"/>
        <geom class="visual" type="sphere" size="0.06"/>
        <body name="r_thigh" pos="0 0 0">
          <inertial pos="0.005 -0.01 -0.18" mass="8.0" fullinertia="0.1274 0.1274 0.0196 0 0.002 0"/>
          <joint name="r_hip_pitch" axis="0 1 0" range="-2.2 0.6" class="leg"/>
          <geom class="visual" type="capsule" size="0.065" fromto="0 0 -0.03 0 0 -0.39"/>
          <body name="r_shank" pos="0 0 -0.42">
            <inertial pos="0 0 -0.17" mass="4.0" diaginertia="0.0613 0.0613 0.005"/>
            <joint name="r_knee" axis="0 1 0" range="0 2.4" class="leg"/>
            <geom class="visual" type="capsule" size="0.05" fromto="0 0 -0.03 0 0 -0.39"/>
            <geom name="r_knee_pad" class="pad" type="box" size="0.03 0.05 0.04" pos="0.07 0 -0.03"/>
            <site name="r_knee_pad" class="contact_frame" pos="0.1 0 -0.03" quat="0.7071068 0 0.7071068 0"/>
            <body name="r_foot" pos="0 0 -0.42">
              <inertial pos="0.03 0 -0.06" mass="1.7" diaginertia="0.00222 0.00737 0.00857"/>
              <joint name="r_ankle_pitch" axis="0 1 0" range="-0.8 0.8" class="ankle"/>
              <joint name="r_ankle_roll" axis="1 0 0" range="-0.5 0.5" class="ankle"/>
              <geom name="r_sole" class="sole" type="box" size="0.11 0.055 0.01" pos="0.04 0 -0.09"/>
              <site name="r_sole" class="contact_frame" pos="0.04 0 -0.1"/>
              <site name="r_sole_toe_left" class="frame" pos="0.15 0.055 -0.1"/>
              <site name="r_sole_toe_right" class="frame" pos="0.15 -0.055 -0.1"/>
              <site name="r_sole_heel_left" class="frame" pos="-0.07 0.055 -0.1"/>
              <site name="r_sole_heel_right" class="frame" pos="-0.07 -0.055 -0.1"/>
            </body>
          </body>
        </body>
      </body>
      <body name="torso" pos="0 0 0.1">
        <inertial pos="-0.02 0 0.2" mass="15.2" fullinertia="0.4117 0.3357 0.2343 0 0.003 0"/>
        <joint name="waist_yaw" axis="0 0 1" range="-1.0 1.0" class="leg"/>
        <geom name="torso" class="body_collision" type="box" size="0.12 0.17 0.2" pos="0 0 0.2"/>
        <body name="head" pos="0 0 0.55">
          <inertial pos="0.01 0 0" mass="4.0" diaginertia="0.016 0.016 0.016"/>
          <geom name="head" class="body_collision" type="sphere" size="0.1"/>
          <site name="head" class="frame" pos="0 0 0"/>
        </body>
        <body name="l_shoulder" pos="0 0.2 0.35">
          <inertial pos="0 0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
          <joint name="l_shoulder_pitch" axis="0 1 0" range="-3.0 3.0" class="arm"/>
          <joint name="l_shoulder_roll" axis="1 0 0" range="-0.2 2.8" class="arm"/>
          <geom class="visual" type="sphere" size="0.055"/>
          <body name="l_upper_arm" pos="0 0.05 -0.05">
            <inertial pos="0 0 -0.13" mass="2.5" diaginertia="0.0203 0.0203 0.0031"/>
            <joint name="l_shoulder_yaw" axis="0 0 1" range="-1.5 1.5" class="arm"/>
            <geom class="visual" type="capsule" size="0.045" fromto="0 0 0 0 0 -0.27"/>
            <body name="l_forearm" pos="0 0 -0.3">
              <inertial pos="0 0 -0.12" mass="1.5" diaginertia="0.0104 0.0104 0.0012"/>
              <joint name="l_elbow" axis="0 1 0" range="-2.5 0" class="arm"/>
              <geom class="visual" type="capsule" size="0.04" fromto="0 0 0 0 0 -0.25"/>
              <body name="l_hand" pos="0 0 -0.28">
                <inertial pos="0 0 -0.08" mass="0.9" diaginertia="0.001 0.001 0.0008"/>
                <joint name="l_forearm_yaw" axis="0 0 1" range="-1.5 1.5" class="wrist"/>
                <joint name="l_wrist_pitch" axis="0 1 0" range="-1.0 1.0" class="wrist"/>
                <geom name="l_hand" class="pad" type="box" size="0.045 0.02 0.06" pos="0 0 -0.08"/>
                <site name="l_hand" class="contact_frame" pos="0 0 -0.14" quat="0 1 0 0"/>
              </body>
            </body>
          </body>
        </body>
        <body name="r_shoulder" pos="0 -0.2 0.35">
          <inertial pos="0 -0.03 0" mass="2.0" diaginertia="0.003 0.003 0.003"/>
          <joint name="r_shoulder_pitch" axis="0 1 0" range="-3.0 3.0" class="arm"/>
          <joint name="r_shoulder_roll" axis="1 0 0" range="-2.8 0.2" class="arm"/>
          <geom class="visual" type="sphere" size="0.055"/>
          <body name="r_upper_arm" pos="0 -0.05 -0.05">
            <inertial pos="0 0 -0.13" mass="2.5" diaginertia="0.0203 0.0203 0.0031"/>
            <joint name="r_shoulder_yaw" axis="0 0 1" range="-1.5 1.5" class="arm"/>
            <geom class="visual" type="capsule" size="0.045" fromto="0 0 0 0 0 -0.27"/>
            <body name="r_forearm" pos="0 0 -0.3">
              <inertial pos="0 0 -0.12" mass="1.5" diaginertia="0.0104 0.0104 0.0012"/>
              <joint name="r_elbow" axis="0 1 0" range="-2.5 0" class="arm"/>
              <geom class="visual" type="capsule" size="0.04" fromto="0 0 0 0 0 -0.25"/>
              <body name="r_hand" pos="0 0 -0.28">
                <inertial pos="0 0 -0.08" mass="0.9" diaginertia="0.001 0.001 0.0008"/>
                <joint name="r_forearm_yaw" axis="0 0 1" range="-1.5 1.5" class="wrist"/>
                <joint name="r_wrist_pitch" axis="0 1 0" range="-1.0 1.0" class="wrist"/>
                <geom name="r_hand" class="pad" type="box" size="0.045 0.02 0.06" pos="0 0 -0.08"/>
                <site name="r_hand" class="contact_frame" pos="0 0 -0.14" quat="0 1 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="l_hip_yaw" joint="l_hip_yaw" ctrlrange="-150 150"/>
    <motor name="l_hip_roll" joint="l_hip_roll" ctrlrange="-150 150"/>
    <motor name="l_hip_pitch" joint="l_hip_pitch" ctrlrange="-200 200"/>
    <motor name="l_knee" joint="l_knee" ctrlrange="-200 200"/>
    <motor name="l_ankle_pitch" joint="l_ankle_pitch" ctrlrange="-100 100"/>
    <motor name="l_ankle_roll" joint="l_ankle_roll" ctrlrange="-100 100"/>
    <motor name="r_hip_yaw" joint="r_hip_yaw" ctrlrange="-150 150"/>
    <motor name="r_hip_roll" joint="r_hip_roll" ctrlrange="-150 150"/>
    <motor name="r_hip_pitch" joint="r_hip_pitch" ctrlrange="-200 200"/>
    <motor name="r_knee" joint="r_knee" ctrlrange="-200 200"/>
    <motor name="r_ankle_pitch" joint="r_ankle_pitch" ctrlrange="-100 100"/>
    <motor name="r_ankle_roll" joint="r_ankle_roll" ctrlrange="-100 100"/>
    <motor name="waist_yaw" joint="waist_yaw" ctrlrange="-150 150"/>
    <motor name="l_shoulder_pitch" joint="l_shoulder_pitch" ctrlrange="-100 100"/>
    <motor name="l_shoulder_roll" joint="l_shoulder_roll" ctrlrange="-100 100"/>
    <motor name="l_shoulder_yaw" joint="l_shoulder_yaw" ctrlrange="-60 60"/>
    <motor name="l_elbow" joint="l_elbow" ctrlrange="-60 60"/>
    <motor name="l_forearm_yaw" joint="l_forearm_yaw" ctrlrange="-20 20"/>
    <motor name="l_wrist_pitch" joint="l_wrist_pitch" ctrlrange="-20 20"/>
    <motor name="r_shoulder_pitch" joint="r_shoulder_pitch" ctrlrange="-100 100"/>
    <motor name="r_shoulder_roll" joint="r_shoulder_roll" ctrlrange="-100 100"/>
    <motor name="r_shoulder_yaw" joint="r_shoulder_yaw" ctrlrange="-60 60"/>
    <motor name="r_elbow" joint="r_elbow" ctrlrange="-60 60"/>
    <motor name="r_forearm_yaw" joint="r_forearm_yaw" ctrlrange="-20 20"/>
    <motor name="r_wrist_pitch" joint="r_wrist_pitch" ctrlrange="-20 20"/>
  </actuator>

  <keyframe>
    <key name="stand" qpos="0 0 0.990568 1 0 0 0 0 0 -0.15 0.3 -0.15 0 0 0 -0.15 0.3 -0.15 0 0 0.1 0.15 0 -0.4 0 0 0.1 -0.15 0 -0.4 0 0"/>
  </keyframe>
</mujoco>
