<!-- red bear: a sitting plush bear; soft, high friction, heavy bottom; does not roll and rarely
     changes its pose when pushed. It sits on a flat seat (the squashed plush under it): on the
     ellipsoid's lowest point and its legs alone it rocked, and a push toppled it in about a
     third of the pushes (experiment III-A, seed 1: 9 of 30, against 1 of 30 on the seat). Its
     plush is tufted with darker red (a 16x16 random-mark texture per cube face): in one flat red
     the same side seen again after a push matched its own view with a likelihood of about 0.1,
     views split (34 views of 60 images) and the main view "changed" in a third of the pushes,
     though only 2 of 30 turned the bear by more than 30 degrees.
     Its geoms are of the world's `plush` class: priority 2 in every contact, so the plush keeps its own friction
     (1.0, torsional 0.02, rolling 0.003, all six contact dimensions) against the hands as well:
     the robot's closed hand pushes with the hard plastic backs of its fingers (priority 1,
     friction 0.3, no torsion; right for a can or a ball, which roll off them), against which the
     bear slid and spun about the contact point like a hard toy. With the fabric's grip, a push
     of experiment III-A (seeds 1-5) turns it by 7 degrees in the median instead of 13 (upper
     quartile 11 instead of 21), and its main view changes in 10 % of the pushes instead of 17 %. -->
<mujoco model="red_bear">
  <asset>
    <texture name="red_bear_tufts" type="cube" builtin="flat" rgb1="0.75 0.12 0.12" rgb2="0.75 0.12 0.12" mark="random" random="0.25" markrgb="0.35 0.03 0.03" width="16" height="16"/>
    <material name="red_bear_plush" texture="red_bear_tufts" rgba="1 1 1 1" specular="0.02"/>
    <material name="red_bear_muzzle" rgba="0.95 0.8 0.7 1" specular="0.02"/>
    <material name="red_bear_eye" rgba="0.05 0.05 0.05 1"/>
  </asset>
  <body name="red_bear" childclass="plush">
    <inertial pos="0.018 0 0.045" mass="0.25" diaginertia="0.0005 0.0005 0.0004"/>
    <geom name="red_bear_body" type="ellipsoid" pos="0 0 0.058" size="0.045 0.05 0.058" material="red_bear_plush"/>
    <geom name="red_bear_seat" type="cylinder" pos="0.01 0 0.008" size="0.042 0.008" material="red_bear_plush"/>
    <geom name="red_bear_head" type="sphere" pos="0.005 0 0.145" size="0.042" material="red_bear_plush"/>
    <geom name="red_bear_muzzle" type="sphere" pos="0.04 0 0.138" size="0.016" material="red_bear_muzzle"/>
    <geom name="red_bear_ear_l" type="sphere" pos="0 0.032 0.18" size="0.015" material="red_bear_plush"/>
    <geom name="red_bear_ear_r" type="sphere" pos="0 -0.032 0.18" size="0.015" material="red_bear_plush"/>
    <geom name="red_bear_eye_l" class="visual" type="sphere" pos="0.037 0.016 0.155" size="0.005" material="red_bear_eye"/>
    <geom name="red_bear_eye_r" class="visual" type="sphere" pos="0.037 -0.016 0.155" size="0.005" material="red_bear_eye"/>
    <geom name="red_bear_belly" class="visual" type="ellipsoid" pos="0.028 0 0.055" size="0.02 0.03 0.035" material="red_bear_muzzle"/>
    <geom name="red_bear_arm_l" type="capsule" fromto="0.01 0.045 0.085 0.035 0.055 0.045" size="0.014" material="red_bear_plush"/>
    <geom name="red_bear_arm_r" type="capsule" fromto="0.01 -0.045 0.085 0.035 -0.055 0.045" size="0.014" material="red_bear_plush"/>
    <geom name="red_bear_leg_l" type="capsule" fromto="0.01 0.028 0.016 0.06 0.032 0.016" size="0.016" material="red_bear_plush"/>
    <geom name="red_bear_leg_r" type="capsule" fromto="0.01 -0.028 0.016 0.06 -0.032 0.016" size="0.016" material="red_bear_plush"/>
  </body>
</mujoco>
