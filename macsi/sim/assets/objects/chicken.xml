<!-- chicken: a tall, light plastic chicken on small feet; topples easily when pushed. Its
     feathers have darker tips (a random-mark texture), detail for the keypoints to hold on to. -->
<mujoco model="chicken">
  <asset>
    <texture name="chicken_feather_tips" type="cube" builtin="flat" rgb1="0.97 0.85 0.2" rgb2="0.97 0.85 0.2" mark="random" random="0.25" markrgb="0.8 0.55 0.1" width="16" height="16"/>
    <material name="chicken_feathers" texture="chicken_feather_tips" rgba="1 1 1 1" specular="0.1"/>
    <material name="chicken_comb" rgba="0.85 0.1 0.1 1"/>
    <material name="chicken_beak" rgba="0.95 0.5 0.05 1"/>
    <material name="chicken_eye" rgba="0.05 0.05 0.05 1"/>
  </asset>
  <body name="chicken" childclass="object">
    <inertial pos="0 0 0.085" mass="0.045" diaginertia="0.00008 0.00008 0.00004"/>
    <geom name="chicken_foot_l" type="box" pos="0.005 0.014 0.004" size="0.018 0.007 0.004" material="chicken_beak"/>
    <geom name="chicken_foot_r" type="box" pos="0.005 -0.014 0.004" size="0.018 0.007 0.004" material="chicken_beak"/>
    <geom name="chicken_legs" type="capsule" fromto="0 0 0.008 0 0 0.035" size="0.008" material="chicken_beak"/>
    <geom name="chicken_body" type="ellipsoid" pos="-0.005 0 0.08" size="0.045 0.034 0.045" material="chicken_feathers"/>
    <geom name="chicken_tail" type="box" pos="-0.05 0 0.105" size="0.012 0.02 0.02" euler="0 -30 0" material="chicken_feathers"/>
    <geom name="chicken_head" type="sphere" pos="0.03 0 0.145" size="0.026" material="chicken_feathers"/>
    <geom name="chicken_comb" type="box" pos="0.03 0 0.176" size="0.014 0.004 0.008" material="chicken_comb"/>
    <geom name="chicken_beak" type="box" pos="0.058 0 0.142" size="0.01 0.007 0.005" material="chicken_beak"/>
    <geom name="chicken_eye_l" class="visual" type="sphere" pos="0.048 0.013 0.153" size="0.004" material="chicken_eye"/>
    <geom name="chicken_eye_r" class="visual" type="sphere" pos="0.048 -0.013 0.153" size="0.004" material="chicken_eye"/>
    <geom name="chicken_wing_l" class="visual" type="ellipsoid" pos="-0.005 0.033 0.085" size="0.03 0.004 0.02" material="chicken_comb"/>
    <geom name="chicken_wing_r" class="visual" type="ellipsoid" pos="-0.005 -0.033 0.085" size="0.03 0.004 0.02" material="chicken_comb"/>
  </body>
</mujoco>
