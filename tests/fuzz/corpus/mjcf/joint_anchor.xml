<!-- mjcf2model must reject this: a hinge whose anchor is off the body origin. -->
<mujoco>
  <worldbody>
    <body name="base">
      <freejoint/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
      <body name="link" pos="0 0 -0.2">
        <joint name="hinge" type="hinge" pos="0 0 0.05" axis="0 1 0"/>
        <inertial pos="0 0 -0.1" mass="1" diaginertia="0.1 0.1 0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
