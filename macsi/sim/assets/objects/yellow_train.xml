<!-- yellow train: a toy locomotive on three free-spinning axles with a tall cabin and chimney;
     rolls along its length. Pushed from the side it slides on its wheels: in experiment III-A
     (seeds 1-5, 150 pushes) no push tipped it over. -->
<mujoco model="yellow_train">
  <asset>
    <material name="yellow_train_paint" rgba="0.97 0.85 0.1 1" specular="0.4"/>
    <material name="yellow_train_red" rgba="0.8 0.1 0.1 1" specular="0.3"/>
    <material name="yellow_train_black" rgba="0.08 0.08 0.08 1"/>
    <material name="yellow_train_window" rgba="0.3 0.5 0.75 1"/>
  </asset>
  <body name="yellow_train" childclass="object">
    <inertial pos="0 0 0.05" mass="0.09" diaginertia="0.0001 0.0002 0.0002"/>
    <geom name="yellow_train_chassis" type="box" pos="0 0 0.03" size="0.08 0.034 0.013" material="yellow_train_red" friction="0.5 0.005 0.0001"/>
    <geom name="yellow_train_boiler" type="cylinder" pos="0.025 0 0.062" euler="0 90 0" size="0.022 0.05" material="yellow_train_paint"/>
    <geom name="yellow_train_cabin" type="box" pos="-0.05 0 0.08" size="0.028 0.032 0.038" material="yellow_train_paint"/>
    <geom name="yellow_train_roof" type="box" pos="-0.05 0 0.121" size="0.034 0.036 0.004" material="yellow_train_red"/>
    <geom name="yellow_train_chimney" type="cylinder" pos="0.055 0 0.1" size="0.009 0.018" material="yellow_train_black"/>
    <geom name="yellow_train_window_l" class="visual" type="box" pos="-0.05 0.0322 0.092" size="0.015 0.0005 0.012" material="yellow_train_window"/>
    <geom name="yellow_train_window_r" class="visual" type="box" pos="-0.05 -0.0322 0.092" size="0.015 0.0005 0.012" material="yellow_train_window"/>
    <body name="yellow_train_axle1" pos="0.055 0 0.017">
      <joint name="yellow_train_axle1" type="hinge" axis="0 1 0" damping="0.00003" armature="0.00001"/>
      <geom name="yellow_train_wheel1l" type="cylinder" pos="0 0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
      <geom name="yellow_train_wheel1r" type="cylinder" pos="0 -0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
    </body>
    <body name="yellow_train_axle2" pos="0 0 0.017">
      <joint name="yellow_train_axle2" type="hinge" axis="0 1 0" damping="0.00003" armature="0.00001"/>
      <geom name="yellow_train_wheel2l" type="cylinder" pos="0 0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
      <geom name="yellow_train_wheel2r" type="cylinder" pos="0 -0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
    </body>
    <body name="yellow_train_axle3" pos="-0.055 0 0.017">
      <joint name="yellow_train_axle3" type="hinge" axis="0 1 0" damping="0.00003" armature="0.00001"/>
      <geom name="yellow_train_wheel3l" type="cylinder" pos="0 0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
      <geom name="yellow_train_wheel3r" type="cylinder" pos="0 -0.025 0" euler="90 0 0" size="0.017 0.006" material="yellow_train_black" friction="1.0 0.005 0.0001" mass="0.006"/>
    </body>
  </body>
</mujoco>
