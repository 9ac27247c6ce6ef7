<!-- blue soda can: an empty aluminium can with a white band; stands upright or lies on its side,
     where it rolls along its axis. -->
<mujoco model="blue_soda_can">
  <asset>
    <material name="blue_soda_can_paint" rgba="0.1 0.25 0.75 1" specular="0.5" shininess="0.6"/>
    <material name="blue_soda_can_band" rgba="0.9 0.9 0.95 1" specular="0.3"/>
    <material name="blue_soda_can_metal" rgba="0.75 0.75 0.78 1" specular="0.8"/>
  </asset>
  <body name="blue_soda_can" childclass="object">
    <inertial pos="0 0 0.061" mass="0.04" diaginertia="0.00006 0.00006 0.00002"/>
    <geom name="blue_soda_can_shell" type="cylinder" pos="0 0 0.061" size="0.033 0.061" material="blue_soda_can_paint" condim="6" friction="0.5 0.005 0.002"/>
    <geom name="blue_soda_can_band" class="visual" type="cylinder" pos="0 0 0.075" size="0.0334 0.014" material="blue_soda_can_band"/>
    <geom name="blue_soda_can_logo" class="visual" type="box" pos="0.0322 0 0.045" size="0.002 0.012 0.012" material="blue_soda_can_band"/>
    <geom name="blue_soda_can_lid" class="visual" type="cylinder" pos="0 0 0.1222" size="0.028 0.0004" material="blue_soda_can_metal"/>
  </body>
</mujoco>
