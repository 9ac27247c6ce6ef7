<!-- yellow car: a toy car on four free-spinning wheels; rolls along its length, slides (does not
     roll) sideways. The body shell covers the wheels so that pushes touch the body, not the wheel
     faces (box-on-cylinder-face contacts are unstable). The paint is flecked with darker orange
     (a 16x16 random-mark texture per cube face, like the dog's and the bear's), so that the
     keypoint detector finds more on it than the silhouette and the windows. -->
<mujoco model="yellow_car">
  <asset>
    <texture name="yellow_car_decals" type="cube" builtin="flat" rgb1="0.98 0.8 0.05" rgb2="0.98 0.8 0.05" mark="random" random="0.25" markrgb="0.75 0.35 0.02" width="16" height="16"/>
    <material name="yellow_car_paint" texture="yellow_car_decals" rgba="1 1 1 1" specular="0.5"/>
    <material name="yellow_car_glass" rgba="0.35 0.55 0.75 1" specular="0.6"/>
    <material name="yellow_car_tyre" rgba="0.08 0.08 0.08 1"/>
    <material name="yellow_car_light" rgba="0.95 0.2 0.1 1"/>
  </asset>
  <body name="yellow_car" childclass="object">
    <inertial pos="0 0 0.03" mass="0.12" diaginertia="0.0001 0.0002 0.0002"/>
    <geom name="yellow_car_body" type="box" pos="0 0 0.035" size="0.07 0.036 0.016" material="yellow_car_paint" friction="0.5 0.005 0.0001"/>
    <geom name="yellow_car_cabin" type="box" pos="-0.01 0 0.064" size="0.038 0.032 0.014" material="yellow_car_paint"/>
    <geom name="yellow_car_windscreen" class="visual" type="box" pos="0.0285 0 0.064" size="0.0005 0.028 0.011" material="yellow_car_glass"/>
    <geom name="yellow_car_window_l" class="visual" type="box" pos="-0.01 0.0322 0.066" size="0.03 0.0005 0.009" material="yellow_car_glass"/>
    <geom name="yellow_car_window_r" class="visual" type="box" pos="-0.01 -0.0322 0.066" size="0.03 0.0005 0.009" material="yellow_car_glass"/>
    <geom name="yellow_car_lamp_l" class="visual" type="box" pos="-0.0702 0.022 0.038" size="0.0005 0.008 0.005" material="yellow_car_light"/>
    <geom name="yellow_car_lamp_r" class="visual" type="box" pos="-0.0702 -0.022 0.038" size="0.0005 0.008 0.005" material="yellow_car_light"/>
    <body name="yellow_car_axle_front" pos="0.045 0 0.018">
      <joint name="yellow_car_axle_front" type="hinge" axis="0 1 0" damping="0.00008" armature="0.00001"/>
      <geom name="yellow_car_wheel_fl" type="cylinder" pos="0 0.027 0" euler="90 0 0" size="0.018 0.007" material="yellow_car_tyre" friction="1.0 0.005 0.0001" mass="0.008"/>
      <geom name="yellow_car_wheel_fr" type="cylinder" pos="0 -0.027 0" euler="90 0 0" size="0.018 0.007" material="yellow_car_tyre" friction="1.0 0.005 0.0001" mass="0.008"/>
    </body>
    <body name="yellow_car_axle_rear" pos="-0.045 0 0.018">
      <joint name="yellow_car_axle_rear" type="hinge" axis="0 1 0" damping="0.00008" armature="0.00001"/>
      <geom name="yellow_car_wheel_rl" type="cylinder" pos="0 0.027 0" euler="90 0 0" size="0.018 0.007" material="yellow_car_tyre" friction="1.0 0.005 0.0001" mass="0.008"/>
      <geom name="yellow_car_wheel_rr" type="cylinder" pos="0 -0.027 0" euler="90 0 0" size="0.018 0.007" material="yellow_car_tyre" friction="1.0 0.005 0.0001" mass="0.008"/>
    </body>
  </body>
</mujoco>
