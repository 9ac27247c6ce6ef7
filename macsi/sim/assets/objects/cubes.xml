<!-- cubes: a patchwork of four plastic cubes of different colours glued into an L; each resting
     side shows a different arrangement of colours, and a push easily tips it onto another side. -->
<mujoco model="cubes">
  <asset>
    <material name="cubes_red" rgba="0.85 0.1 0.1 1" specular="0.3"/>
    <material name="cubes_green" rgba="0.1 0.7 0.2 1" specular="0.3"/>
    <material name="cubes_blue" rgba="0.1 0.25 0.85 1" specular="0.3"/>
    <material name="cubes_yellow" rgba="0.95 0.85 0.1 1" specular="0.3"/>
  </asset>
  <body name="cubes" childclass="object">
    <inertial pos="-0.0125 0 0.0375" mass="0.08" diaginertia="0.00006 0.00008 0.00006"/>
    <geom name="cubes_red" type="box" pos="-0.05 0 0.025" size="0.025 0.025 0.025" material="cubes_red"/>
    <geom name="cubes_green" type="box" pos="0 0 0.025" size="0.025 0.025 0.025" material="cubes_green"/>
    <geom name="cubes_blue" type="box" pos="0.05 0 0.025" size="0.025 0.025 0.025" material="cubes_blue"/>
    <geom name="cubes_yellow" type="box" pos="-0.05 0 0.075" size="0.025 0.025 0.025" material="cubes_yellow"/>
  </body>
</mujoco>
