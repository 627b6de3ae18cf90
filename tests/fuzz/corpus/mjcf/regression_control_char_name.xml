<mujoco>
  <worldbody>
    <body name="a bamq;c">
      <joint name="j-1" type="hinge" axis="0 0 1"/>
      <geom type="sphere" size="0.1"/>
      <site name="s.1" group="3"/>
    </body>
  </worldbody>
  <keyframe><key name="k-1" qpos="0.3"/></keyframe>
</mujoco>
