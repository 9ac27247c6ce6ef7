<!-- gray dog: a toy dog standing on four legs; does not roll; lies on either flank. -->
<mujoco model="gray_dog">
  <asset>
    <material name="gray_dog_fur" rgba="0.55 0.56 0.58 1" specular="0.05"/>
    <material name="gray_dog_dark" rgba="0.25 0.25 0.27 1"/>
  </asset>
  <body name="gray_dog" childclass="object">
    <inertial pos="0 0 0.06" mass="0.15" diaginertia="0.0003 0.0005 0.0005"/>
    <geom name="gray_dog_body" type="box" pos="0 0 0.065" size="0.07 0.032 0.03" material="gray_dog_fur"/>
    <geom name="gray_dog_head" type="box" pos="0.085 0 0.105" size="0.03 0.028 0.028" material="gray_dog_fur"/>
    <geom name="gray_dog_snout" type="box" pos="0.122 0 0.095" size="0.012 0.016 0.013" material="gray_dog_dark"/>
    <geom name="gray_dog_ear_l" type="box" pos="0.075 0.03 0.125" size="0.012 0.006 0.022" euler="20 0 0" material="gray_dog_dark"/>
    <geom name="gray_dog_ear_r" type="box" pos="0.075 -0.03 0.125" size="0.012 0.006 0.022" euler="-20 0 0" material="gray_dog_dark"/>
    <geom name="gray_dog_leg1" type="capsule" fromto="0.05 0.02 0.04 0.05 0.02 0.012" size="0.012" material="gray_dog_fur"/>
    <geom name="gray_dog_leg2" type="capsule" fromto="0.05 -0.02 0.04 0.05 -0.02 0.012" size="0.012" material="gray_dog_fur"/>
    <geom name="gray_dog_leg3" type="capsule" fromto="-0.05 0.02 0.04 -0.05 0.02 0.012" size="0.012" material="gray_dog_fur"/>
    <geom name="gray_dog_leg4" type="capsule" fromto="-0.05 -0.02 0.04 -0.05 -0.02 0.012" size="0.012" material="gray_dog_fur"/>
    <geom name="gray_dog_tail" type="capsule" fromto="-0.07 0 0.08 -0.1 0 0.11" size="0.008" material="gray_dog_dark"/>
  </body>
</mujoco>
