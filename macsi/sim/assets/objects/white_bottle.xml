<!-- white bottle: a plastic bottle with a blue cap and a coloured label; tall, topples when pushed
     high; lying on its side it rolls along its axis. -->
<mujoco model="white_bottle">
  <asset>
    <material name="white_bottle_plastic" rgba="0.94 0.94 0.92 1" specular="0.4"/>
    <material name="white_bottle_label" rgba="0.9 0.45 0.1 1"/>
    <material name="white_bottle_cap" rgba="0.1 0.3 0.8 1"/>
  </asset>
  <body name="white_bottle" childclass="object">
    <inertial pos="0 0 0.065" mass="0.07" diaginertia="0.0002 0.0002 0.00004"/>
    <geom name="white_bottle_body" type="cylinder" pos="0 0 0.065" size="0.035 0.065" material="white_bottle_plastic" condim="6" friction="0.5 0.005 0.002"/>
    <geom name="white_bottle_shoulder" type="cylinder" pos="0 0 0.14" size="0.026 0.01" material="white_bottle_plastic"/>
    <geom name="white_bottle_neck" type="cylinder" pos="0 0 0.162" size="0.014 0.012" material="white_bottle_plastic"/>
    <geom name="white_bottle_cap" type="cylinder" pos="0 0 0.182" size="0.016 0.009" material="white_bottle_cap"/>
    <geom name="white_bottle_label" class="visual" type="cylinder" pos="0 0 0.07" size="0.0353 0.025" material="white_bottle_label"/>
  </body>
</mujoco>
