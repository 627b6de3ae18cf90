<mujoco>
  <worldbody>
    <site name="target" pos="1 0 0"/>
    <body name="link">
      <joint name="j" type="hinge" axis="0 1 0"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
</mujoco>
