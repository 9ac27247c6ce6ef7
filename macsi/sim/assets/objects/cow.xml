<!-- cow: a white toy cow with black spots, horns and an udder; stands on four legs; does not roll. -->
<mujoco model="cow">
  <asset>
    <texture name="cow_spots" type="cube" builtin="flat" rgb1="0.96 0.96 0.94" rgb2="0.96 0.96 0.94" mark="random" random="0.12" markrgb="0.05 0.05 0.05" width="16" height="16"/>
    <material name="cow_hide" texture="cow_spots" rgba="1 1 1 1" specular="0.05"/>
    <material name="cow_pink" rgba="0.95 0.65 0.7 1"/>
    <material name="cow_horn" rgba="0.85 0.8 0.6 1"/>
    <material name="cow_black" rgba="0.08 0.08 0.08 1"/>
  </asset>
  <body name="cow" childclass="object">
    <inertial pos="0 0 0.065" mass="0.18" diaginertia="0.0003 0.0007 0.0007"/>
    <geom name="cow_body" type="box" pos="0 0 0.072" size="0.08 0.037 0.035" material="cow_hide"/>
    <geom name="cow_head" type="box" pos="0.1 0 0.11" size="0.028 0.026 0.03" material="cow_hide"/>
    <geom name="cow_nose" type="box" pos="0.132 0 0.098" size="0.008 0.022 0.016" material="cow_pink"/>
    <geom name="cow_horn_l" type="capsule" fromto="0.095 0.02 0.14 0.09 0.04 0.16" size="0.005" material="cow_horn"/>
    <geom name="cow_horn_r" type="capsule" fromto="0.095 -0.02 0.14 0.09 -0.04 0.16" size="0.005" material="cow_horn"/>
    <geom name="cow_udder" class="visual" type="sphere" pos="-0.03 0 0.038" size="0.014" material="cow_pink"/>
    <geom name="cow_leg1" type="capsule" fromto="0.06 0.024 0.045 0.06 0.024 0.011" size="0.011" material="cow_hide"/>
    <geom name="cow_leg2" type="capsule" fromto="0.06 -0.024 0.045 0.06 -0.024 0.011" size="0.011" material="cow_hide"/>
    <geom name="cow_leg3" type="capsule" fromto="-0.06 0.024 0.045 -0.06 0.024 0.011" size="0.011" material="cow_hide"/>
    <geom name="cow_leg4" type="capsule" fromto="-0.06 -0.024 0.045 -0.06 -0.024 0.011" size="0.011" material="cow_hide"/>
    <geom name="cow_tail" type="capsule" fromto="-0.08 0 0.09 -0.095 0 0.05" size="0.005" material="cow_black"/>
  </body>
</mujoco>
