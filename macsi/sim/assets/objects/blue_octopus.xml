<!-- blue octopus: a soft toy with a round head and eight tentacles spread on the table; does not
     roll; lies upright or on its side. -->
<mujoco model="blue_octopus">
  <asset>
    <material name="blue_octopus_skin" rgba="0.15 0.35 0.8 1" specular="0.05"/>
    <material name="blue_octopus_spot" rgba="0.55 0.75 0.95 1"/>
    <material name="blue_octopus_eye" rgba="0.98 0.98 0.98 1"/>
  </asset>
  <body name="blue_octopus" childclass="object">
    <inertial pos="0 0 0.035" mass="0.1" diaginertia="0.00015 0.00015 0.00015"/>
    <geom name="blue_octopus_head" type="ellipsoid" pos="0 0 0.06" size="0.045 0.045 0.05" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_eye_l" class="visual" type="sphere" pos="0.038 0.016 0.07" size="0.011" material="blue_octopus_eye"/>
    <geom name="blue_octopus_eye_r" class="visual" type="sphere" pos="0.038 -0.016 0.07" size="0.011" material="blue_octopus_eye"/>
    <geom name="blue_octopus_spot1" class="visual" type="sphere" pos="-0.02 0.02 0.1" size="0.012" material="blue_octopus_spot"/>
    <geom name="blue_octopus_spot2" class="visual" type="sphere" pos="-0.015 -0.025 0.095" size="0.01" material="blue_octopus_spot"/>
    <geom name="blue_octopus_arm0" type="capsule" fromto="0.0300 0.0000 0.016 0.0824 0.0210 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm1" type="capsule" fromto="0.0212 0.0212 0.016 0.0434 0.0731 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm2" type="capsule" fromto="0.0000 0.0300 0.016 -0.0210 0.0824 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm3" type="capsule" fromto="-0.0212 0.0212 0.016 -0.0731 0.0434 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm4" type="capsule" fromto="-0.0300 0.0000 0.016 -0.0824 -0.0210 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm5" type="capsule" fromto="-0.0212 -0.0212 0.016 -0.0434 -0.0731 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm6" type="capsule" fromto="-0.0000 -0.0300 0.016 0.0210 -0.0824 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
    <geom name="blue_octopus_arm7" type="capsule" fromto="0.0212 -0.0212 0.016 0.0731 -0.0434 0.011" size="0.011" material="blue_octopus_skin" friction="0.9 0.01 0.002"/>
  </body>
</mujoco>
