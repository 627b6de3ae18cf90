<mujoco>
  <worldbody>
    <body name="link">
      <joint name="j" type="slide" axis="0 0 1"/>
      <geom type="sphere" size="0.1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="a-b" qpos="0.1"/>
    <key name="a_b" qpos="0.2"/>
    <key qpos="0.3"/>
    <key name="key2" qpos="0.4"/>
  </keyframe>
</mujoco>
