<!-- red soda can: an empty aluminium can with a white band; stands upright or lies on its side,
     where it rolls along its axis. -->
<mujoco model="red_soda_can">
  <asset>
    <material name="red_soda_can_paint" rgba="0.8 0.08 0.08 1" specular="0.5" shininess="0.6"/>
    <material name="red_soda_can_band" rgba="0.95 0.95 0.95 1" specular="0.3"/>
    <material name="red_soda_can_metal" rgba="0.75 0.75 0.78 1" specular="0.8"/>
  </asset>
  <body name="red_soda_can" childclass="object">
    <inertial pos="0 0 0.061" mass="0.04" diaginertia="0.00006 0.00006 0.00002"/>
    <geom name="red_soda_can_shell" type="cylinder" pos="0 0 0.061" size="0.033 0.061" material="red_soda_can_paint" condim="6" friction="0.5 0.005 0.002"/>
    <geom name="red_soda_can_band" class="visual" type="cylinder" pos="0 0 0.075" size="0.0334 0.014" material="red_soda_can_band"/>
    <geom name="red_soda_can_logo" class="visual" type="box" pos="0.0322 0 0.045" size="0.002 0.012 0.012" material="red_soda_can_band"/>
    <geom name="red_soda_can_lid" class="visual" type="cylinder" pos="0 0 0.1222" size="0.028 0.0004" material="red_soda_can_metal"/>
  </body>
</mujoco>
