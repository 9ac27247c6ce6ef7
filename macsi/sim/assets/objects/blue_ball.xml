<!-- blue ball: a light rubber ball with white spots; rolls freely. -->
<mujoco model="blue_ball">
  <asset>
    <texture name="blue_ball_tex" type="cube" builtin="flat" rgb1="0.1 0.3 0.9" rgb2="0.1 0.3 0.9" mark="random" random="0.04" markrgb="0.95 0.95 1" width="64" height="64"/>
    <material name="blue_ball_rubber" texture="blue_ball_tex" rgba="1 1 1 1" specular="0.3"/>
  </asset>
  <body name="blue_ball" childclass="object">
    <inertial pos="0 0 0" mass="0.06" diaginertia="0.00006 0.00006 0.00006"/>
    <geom name="blue_ball_shell" type="sphere" pos="0 0 0" size="0.05" material="blue_ball_rubber" condim="6" friction="0.7 0.005 0.0025"/>
  </body>
</mujoco>
