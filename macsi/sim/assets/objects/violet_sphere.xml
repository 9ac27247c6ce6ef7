<!-- blue/violet sphere: a two-coloured plastic sphere (blue and violet patches); rolls freely. -->
<mujoco model="violet_sphere">
  <asset>
    <texture name="violet_sphere_tex" type="cube" builtin="checker" rgb1="0.2 0.25 0.85" rgb2="0.55 0.15 0.7" width="64" height="64"/>
    <material name="violet_sphere_plastic" texture="violet_sphere_tex" rgba="1 1 1 1" specular="0.4"/>
  </asset>
  <body name="violet_sphere" childclass="object">
    <inertial pos="0 0 0" mass="0.08" diaginertia="0.0001 0.0001 0.0001"/>
    <geom name="violet_sphere_shell" type="sphere" pos="0 0 0" size="0.055" material="violet_sphere_plastic" condim="6" friction="0.7 0.005 0.0025"/>
  </body>
</mujoco>
