<mujoco>
  <worldbody>
    <body name="box" pos="0 0 1" euler="0 0 90">
      <joint type="slide" axis="1 1 0"/>
      <geom type="box" size="0.1 0.2 0.3" density="500"/>
      <body name="arm" pos="0.1 0 0">
        <joint type="hinge" axis="0 1 0" range="-90 90"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
      </body>
    </body>
  </worldbody>
</mujoco>
