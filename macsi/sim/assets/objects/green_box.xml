<!-- green box: a rigid cardboard box with a printed label on top and a stripe on one side;
     slides when pushed; three different resting faces. -->
<mujoco model="green_box">
  <asset>
    <material name="green_box_card" rgba="0.15 0.6 0.25 1" specular="0.1"/>
    <material name="green_box_label" rgba="0.95 0.92 0.75 1"/>
    <material name="green_box_stripe" rgba="0.05 0.3 0.1 1"/>
  </asset>
  <body name="green_box" childclass="object">
    <inertial pos="0 0 0.035" mass="0.2" diaginertia="0.0003 0.0004 0.0005"/>
    <geom name="green_box_shell" type="box" pos="0 0 0.035" size="0.065 0.045 0.035" material="green_box_card" friction="0.5 0.005 0.0001"/>
    <geom name="green_box_label" class="visual" type="box" pos="0.01 0 0.0702" size="0.035 0.03 0.0004" material="green_box_label"/>
    <geom name="green_box_stripe" class="visual" type="box" pos="0 0.0452 0.035" size="0.065 0.0004 0.012" material="green_box_stripe"/>
    <geom name="green_box_dot" class="visual" type="box" pos="0.0652 0 0.035" size="0.0004 0.02 0.02" material="green_box_label"/>
  </body>
</mujoco>
