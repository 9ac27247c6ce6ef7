<!-- cubes: a patchwork of four plastic cubes glued into an L. Each cube has faces of different
     colours (thin visual plates over the collision boxes), so every resting side shows a different
     arrangement of colours, and a push easily tips it onto another side. -->
<mujoco model="cubes">
  <asset>
    <material name="cubes_red" rgba="0.85 0.1 0.1 1" specular="0.3"/>
    <material name="cubes_green" rgba="0.1 0.7 0.2 1" specular="0.3"/>
    <material name="cubes_blue" rgba="0.1 0.25 0.85 1" specular="0.3"/>
    <material name="cubes_yellow" rgba="0.95 0.85 0.1 1" specular="0.3"/>
    <material name="cubes_white" rgba="0.95 0.95 0.92 1" specular="0.3"/>
    <material name="cubes_orange" rgba="0.98 0.5 0.05 1" specular="0.3"/>
    <material name="cubes_cyan" rgba="0.1 0.75 0.8 1" specular="0.3"/>
  </asset>
  <body name="cubes" childclass="object">
    <inertial pos="-0.0125 0 0.0375" mass="0.08" diaginertia="0.00006 0.00008 0.00006"/>
    <geom name="cubes_red" type="box" pos="-0.05 0 0.025" size="0.025 0.025 0.025" material="cubes_red"/>
    <geom name="cubes_red_mx" class="visual" type="box" pos="-0.0754 0.0000 0.0250" size="0.0012 0.0230 0.0230" material="cubes_white"/>
    <geom name="cubes_red_py" class="visual" type="box" pos="-0.0500 0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_red"/>
    <geom name="cubes_red_my" class="visual" type="box" pos="-0.0500 -0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_cyan"/>
    <geom name="cubes_red_mz" class="visual" type="box" pos="-0.0500 0.0000 -0.0004" size="0.0230 0.0230 0.0012" material="cubes_orange"/>
    <geom name="cubes_green" type="box" pos="0 0 0.025" size="0.025 0.025 0.025" material="cubes_green"/>
    <geom name="cubes_green_py" class="visual" type="box" pos="0.0000 0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_green"/>
    <geom name="cubes_green_my" class="visual" type="box" pos="0.0000 -0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_white"/>
    <geom name="cubes_green_pz" class="visual" type="box" pos="0.0000 0.0000 0.0504" size="0.0230 0.0230 0.0012" material="cubes_orange"/>
    <geom name="cubes_green_mz" class="visual" type="box" pos="0.0000 0.0000 -0.0004" size="0.0230 0.0230 0.0012" material="cubes_cyan"/>
    <geom name="cubes_blue" type="box" pos="0.05 0 0.025" size="0.025 0.025 0.025" material="cubes_blue"/>
    <geom name="cubes_blue_px" class="visual" type="box" pos="0.0754 0.0000 0.0250" size="0.0012 0.0230 0.0230" material="cubes_cyan"/>
    <geom name="cubes_blue_py" class="visual" type="box" pos="0.0500 0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_blue"/>
    <geom name="cubes_blue_my" class="visual" type="box" pos="0.0500 -0.0254 0.0250" size="0.0230 0.0012 0.0230" material="cubes_yellow"/>
    <geom name="cubes_blue_pz" class="visual" type="box" pos="0.0500 0.0000 0.0504" size="0.0230 0.0230 0.0012" material="cubes_white"/>
    <geom name="cubes_blue_mz" class="visual" type="box" pos="0.0500 0.0000 -0.0004" size="0.0230 0.0230 0.0012" material="cubes_red"/>
    <geom name="cubes_yellow" type="box" pos="-0.05 0 0.075" size="0.025 0.025 0.025" material="cubes_yellow"/>
    <geom name="cubes_yellow_mx" class="visual" type="box" pos="-0.0754 0.0000 0.0750" size="0.0012 0.0230 0.0230" material="cubes_green"/>
    <geom name="cubes_yellow_px" class="visual" type="box" pos="-0.0246 0.0000 0.0750" size="0.0012 0.0230 0.0230" material="cubes_blue"/>
    <geom name="cubes_yellow_py" class="visual" type="box" pos="-0.0500 0.0254 0.0750" size="0.0230 0.0012 0.0230" material="cubes_yellow"/>
    <geom name="cubes_yellow_my" class="visual" type="box" pos="-0.0500 -0.0254 0.0750" size="0.0230 0.0012 0.0230" material="cubes_red"/>
    <geom name="cubes_yellow_pz" class="visual" type="box" pos="-0.0500 0.0000 0.1004" size="0.0230 0.0230 0.0012" material="cubes_cyan"/>
  </body>
</mujoco>
