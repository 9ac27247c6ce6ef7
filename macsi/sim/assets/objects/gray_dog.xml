<!-- gray dog: a toy dog standing on four legs; does not roll; lies on either flank. Its fur is
     flecked with darker patches (a 16x16 random-mark texture per cube face): a single flat grey
     gave the keypoint detector only the shading and the silhouette, and the same flank seen
     again after a push matched its own view so weakly that views split (31 views of 60 images in
     experiment III-A, seed 1). -->
<mujoco model="gray_dog">
  <asset>
    <texture name="gray_dog_patches" type="cube" builtin="flat" rgb1="0.55 0.56 0.58" rgb2="0.55 0.56 0.58" mark="random" random="0.25" markrgb="0.3 0.3 0.32" width="16" height="16"/>
    <material name="gray_dog_fur" texture="gray_dog_patches" rgba="1 1 1 1" specular="0.05"/>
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
