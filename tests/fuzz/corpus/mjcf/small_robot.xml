<mujoco model="small">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="base" pos="0 0 0.5">
      <freejoint/>
      <inertial pos="0 0 0" mass="2" diaginertia="0.02 0.03 0.04"/>
      <site name="imu" pos="0 0 0.05"/>
      <body name="thigh" pos="0.1 0 0" quat="0.9238795 0 0.3826834 0">
        <joint name="hip_x" type="hinge" axis="1 0 0" range="-0.5 0.5" armature="0.01" damping="0.1"/>
        <joint name="hip_y" type="hinge" axis="0 1 0" range="-1 1"/>
        <inertial pos="0 0 -0.1" mass="0.5" fullinertia="0.003 0.002 0.001 0.0001 0 0"/>
        <body name="shin" pos="0 0 -0.2">
          <joint name="knee" type="slide" axis="0 0 1" limited="false"/>
          <inertial pos="0 0 -0.1" quat="1 0 0 0" mass="0.3" diaginertia="0.001 0.001 0.0005"/>
          <site name="foot" pos="0 0 -0.2" group="3"/>
          <body name="toe" pos="0 0 -0.21">
            <inertial pos="0 0 0" mass="0.01" diaginertia="1e-6 1e-6 1e-6"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="hip_x" gear="6" ctrlrange="-2 3" ctrllimited="true"/>
    <motor joint="hip_y" forcerange="-10 10" forcelimited="true"/>
    <position joint="knee" kp="50" ctrlrange="-0.1 0.1" ctrllimited="true" forcerange="-5 5" forcelimited="true"/>
  </actuator>
  <keyframe>
    <key name="stand" qpos="0 0 0.5 1 0 0 0 0.1 -0.2 0.05"/>
    <key qpos="0 0 0.4 1 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
