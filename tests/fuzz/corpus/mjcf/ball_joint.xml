<!-- mjcf2model must reject this: ball joints are not supported by core/model. -->
<mujoco>
  <worldbody>
    <body name="base">
      <freejoint/>
      <inertial pos="0 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>
      <body name="link" pos="0 0 -0.2">
        <joint name="ball" type="ball"/>
        <inertial pos="0 0 -0.1" mass="1" diaginertia="0.1 0.1 0.1"/>
      </body>
    </body>
  </worldbody>
</mujoco>
