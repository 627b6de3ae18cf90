<mujoco>
  <worldbody>
    <body name="a b&amp;c">
      <joint name="j-1" type="hinge" axis="0 1 1"/>z
      <geom type="sphere" size="inf"/>
   ØßßÃsite name="s.1" group="3"/>
    </body>
  </worldbody>
  <keyframe><key name="kFFFFFFFFFFFFBFFFFF.3"/></keyframe>
</mujoco>
