<!--
  The MACSi tabletop world: a child-sized humanoid upper body at a table, the caregiver's hand and
  forearm on the other side, an RGB-D sensor above the table and a storage shelf (out of the
  sensor's view) where the caregiver keeps the objects that are not on the table.

  Robot frame = MuJoCo world frame: origin at the robot's waist, x forward (towards the caregiver),
  y to the robot's left, z up, metres. The table top is the plane z = 0.

  Collision groups (contype / conaffinity bits):
    1 table and floor, 2 objects, 4 robot hands and forearms, 8 robot trunk and upper arms,
    16 caregiver. Objects collide with everything; robot hands with the table and objects; the
    robot trunk and the caregiver only with objects.
  The scene builder (macsi/sim/scene_builder.cc) appends the objects, their free joints and the
  attachment welds, and sets sizes and the offscreen buffer.
-->
<mujoco model="macsi_tabletop">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="Euler" cone="elliptic" impratio="2" jacobian="sparse"/>
  <size njmax="2000" nconmax="400"/>
  <!-- fixed extent: the near and far clipping planes below are fractions of it (2 cm, 8 m) -->
  <statistic extent="2" center="0.4 0 0"/>

  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="0" offsamples="0" numslices="16" numstacks="8"/>
    <map znear="0.01" zfar="4"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0.05 0.05 0.05"/>
  </visual>

  <default>
    <default class="robot">
      <joint damping="1.5" armature="0.02" limited="true"/>
      <geom contype="8" conaffinity="2" rgba="0.85 0.85 0.88 1" friction="1 0.005 0.0001"/>
      <position kp="60" ctrllimited="true" forcelimited="true" forcerange="-30 30"/>
      <default class="hand">
        <geom contype="4" conaffinity="3" rgba="0.75 0.76 0.8 1" condim="4" friction="1.2 0.02 0.0001"/>
      </default>
      <!-- the hard plastic backs of the fingers, a millimetre proud of the rubber pads: the face
           a closed hand pushes with. Their friction (priority over the object's) is that of
           plastic, and they do not resist rolling, so a ball or a lying can rolls off them
           rather than being dragged. A soft toy whose fabric grips them (the plush bear) is of
           the `plush` object class below, whose higher priority keeps its own friction. Not drawn. -->
      <default class="shell">
        <geom contype="4" conaffinity="3" condim="3" friction="0.3 0.005 0.0001" priority="1" group="3" rgba="0 0 0 0" mass="0"/>
      </default>
      <default class="pad">
        <geom contype="4" conaffinity="3" rgba="0.25 0.25 0.28 1" condim="4" friction="1.6 0.03 0.0001" solref="0.004 1" solimp="0.95 0.99 0.001"/>
        <joint type="slide" damping="8" armature="0.01"/>
      </default>
    </default>
    <default class="caregiver">
      <geom contype="16" conaffinity="2" rgba="0.87 0.68 0.55 1" friction="1.2 0.02 0.0001"/>
    </default>
    <default class="object">
      <geom contype="2" conaffinity="31" condim="6" friction="0.6 0.005 0.001" solref="0.005 1"/>
      <!-- a plush toy's fabric grips what it touches: its geoms keep their own friction (priority
           over the fingers' backs) -->
      <default class="plush">
        <geom friction="1.0 0.02 0.003" priority="2"/>
      </default>
    </default>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1"/>
    </default>
  </default>

  <asset>
    <texture name="wood" type="2d" builtin="flat" rgb1="0.62 0.5 0.36" rgb2="0.5 0.4 0.3" mark="random" random="0.03" markrgb="0.55 0.44 0.32" width="256" height="256"/>
    <material name="table_top" texture="wood" texrepeat="4 4" rgba="1 1 1 1" specular="0.1"/>
    <material name="table_leg" rgba="0.35 0.27 0.2 1"/>
    <material name="floor" rgba="0.3 0.32 0.35 1"/>
    <material name="shelf" rgba="0.45 0.4 0.35 1"/>
    <material name="robot_shell" rgba="0.88 0.88 0.9 1" specular="0.3"/>
    <material name="robot_joint" rgba="0.25 0.25 0.3 1"/>
    <material name="skin" rgba="0.87 0.68 0.55 1"/>
    <material name="sleeve" rgba="0.2 0.3 0.55 1"/>
  </asset>

  <worldbody>
    <light name="ceiling" directional="true" pos="0.4 0 3" dir="0 0 -1" diffuse="0.55 0.55 0.55" specular="0.1 0.1 0.1" castshadow="false"/>
    <light name="fill" directional="true" pos="1 1 2" dir="-0.3 -0.3 -1" diffuse="0.15 0.15 0.15" specular="0 0 0" castshadow="false"/>

    <!-- table top: collision plane at z = 0 (planes roll cylinders cleanly; group 3, not drawn),
         visual slab below with its top at z = 0 -->
    <geom name="table" type="plane" pos="0.55 0 0" size="0.5 0.95 0.5" contype="1" conaffinity="6" group="3" rgba="0 0 0 0" condim="3" friction="0.8 0.005 0.0001"/>
    <geom name="table_slab" class="visual" type="box" pos="0.55 0 -0.02" size="0.42 0.9 0.02" material="table_top"/>
    <geom name="table_leg1" class="visual" type="box" pos="0.2 0.85 -0.35" size="0.03 0.03 0.33" material="table_leg"/>
    <geom name="table_leg2" class="visual" type="box" pos="0.2 -0.85 -0.35" size="0.03 0.03 0.33" material="table_leg"/>
    <geom name="table_leg3" class="visual" type="box" pos="0.92 0.85 -0.35" size="0.03 0.03 0.33" material="table_leg"/>
    <geom name="table_leg4" class="visual" type="box" pos="0.92 -0.85 -0.35" size="0.03 0.03 0.33" material="table_leg"/>
    <geom name="shelf_slab" class="visual" type="box" pos="1.45 0 -0.02" size="0.25 1.0 0.02" material="shelf"/>
    <geom name="floor" type="plane" pos="0 0 -0.7" size="4 4 1" contype="1" conaffinity="2" material="floor"/>

    <!-- the RGB-D sensor above the table, tilted 25 degrees forward from vertical; image right = robot's right,
         image bottom = towards the robot. The scene file may move it. -->
    <camera name="overhead" mode="fixed" pos="0.02 0 1.05" xyaxes="0 -1 0 0.9063 0 0.4226" fovy="46"/>

    <!-- ===== robot: child-sized upper body in the spirit of iCub ===== -->
    <body name="robot_base" childclass="robot">
      <geom name="pelvis" type="box" pos="-0.06 0 -0.08" size="0.07 0.1 0.06" material="robot_shell"/>
      <geom name="seat" class="visual" type="box" pos="-0.08 0 -0.2" size="0.12 0.16 0.05" material="robot_joint"/>
      <body name="torso" pos="0 0 0">
        <joint name="torso_yaw" axis="0 0 1" range="-40 40"/>
        <joint name="torso_pitch" axis="0 1 0" range="-10 35"/>
        <inertial pos="-0.04 0 0.18" mass="3" diaginertia="0.035 0.035 0.02"/>
        <geom name="chest" type="capsule" fromto="-0.05 0 0.04 -0.05 0 0.31" size="0.075" material="robot_shell"/>
        <geom name="shoulders" type="capsule" fromto="-0.04 -0.11 0.34 -0.04 0.11 0.34" size="0.035" material="robot_shell"/>
        <body name="head" pos="-0.03 0 0.43">
          <joint name="neck_pan" axis="0 0 1" range="-60 60"/>
          <joint name="neck_tilt" axis="0 1 0" range="-20 60"/>
          <inertial pos="0 0 0.02" mass="0.6" diaginertia="0.002 0.002 0.002"/>
          <geom name="neck" type="capsule" fromto="0 0 -0.07 0 0 0" size="0.025" material="robot_joint"/>
          <geom name="skull" type="sphere" pos="0 0 0.04" size="0.075" material="robot_shell"/>
          <geom name="eye_l" class="visual" type="sphere" pos="0.065 0.03 0.045" size="0.013" rgba="0.1 0.1 0.1 1"/>
          <geom name="eye_r" class="visual" type="sphere" pos="0.065 -0.03 0.045" size="0.013" rgba="0.1 0.1 0.1 1"/>
          <camera name="head" pos="0.075 0 0.045" xyaxes="0 -1 0 0 0 1" fovy="55"/>
        </body>

        <!-- left arm (y > 0). q = 0: arm hanging down. -->
        <body name="l_upper_arm" pos="-0.04 0.14 0.34">
          <joint name="l_shoulder_pitch" axis="0 1 0" range="-170 40"/>
          <joint name="l_shoulder_roll" axis="1 0 0" range="-15 110"/>
          <joint name="l_shoulder_yaw" axis="0 0 1" range="-90 90"/>
          <inertial pos="0 0 -0.11" mass="0.5" diaginertia="0.002 0.002 0.0004"/>
          <geom name="l_upper_arm" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.03" material="robot_shell"/>
          <body name="l_forearm" pos="0 0 -0.22">
            <joint name="l_elbow" axis="0 1 0" range="-140 0"/>
            <inertial pos="0 0 -0.1" mass="0.3" diaginertia="0.001 0.001 0.0002"/>
            <geom name="l_forearm" class="hand" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.025" material="robot_shell"/>
            <body name="l_hand" pos="0 0 -0.2">
              <joint name="l_wrist_prosup" axis="0 0 1" range="-90 90"/>
              <joint name="l_wrist_pitch" axis="0 1 0" range="-95 95"/>
              <joint name="l_wrist_yaw" axis="1 0 0" range="-45 45"/>
              <inertial pos="0 0 -0.05" mass="0.2" diaginertia="0.0004 0.0004 0.0002"/>
              <site name="l_wrist_ft" pos="0 0 0"/>
              <geom name="l_palm" class="hand" type="box" pos="0 0 -0.035" size="0.03 0.02 0.022"/>
              <!-- a magenta marker on the back of the hand, for the camera calibration routine -->
              <geom name="l_marker" class="visual" type="sphere" pos="0.032 0 -0.035" size="0.012" rgba="1 0 1 1"/>
              <site name="l_grasp" pos="0 0 -0.105" size="0.005" rgba="1 0 0 0"/>
              <body name="l_finger_a" pos="0 0 -0.06">
                <joint name="l_finger_a" class="pad" axis="0 1 0" range="0 0.06"/>
                <geom name="l_pad_a" class="pad" type="box" pos="0 0.012 -0.04" size="0.022 0.008 0.045"/>
                <geom name="l_back_a" class="shell" type="box" pos="0 0.021 -0.04" size="0.022 0.001 0.045"/>
                <site name="l_touch_a" type="box" pos="0 0.004 -0.04" size="0.023 0.004 0.046" rgba="0 0 0 0"/>
              </body>
              <body name="l_finger_b" pos="0 0 -0.06">
                <joint name="l_finger_b" class="pad" axis="0 -1 0" range="0 0.06"/>
                <geom name="l_pad_b" class="pad" type="box" pos="0 -0.012 -0.04" size="0.022 0.008 0.045"/>
                <geom name="l_back_b" class="shell" type="box" pos="0 -0.021 -0.04" size="0.022 0.001 0.045"/>
                <site name="l_touch_b" type="box" pos="0 -0.004 -0.04" size="0.023 0.004 0.046" rgba="0 0 0 0"/>
              </body>
            </body>
          </body>
        </body>

        <!-- right arm (y < 0), mirrored: the same joint sign means the mirrored motion. -->
        <body name="r_upper_arm" pos="-0.04 -0.14 0.34">
          <joint name="r_shoulder_pitch" axis="0 1 0" range="-170 40"/>
          <joint name="r_shoulder_roll" axis="-1 0 0" range="-15 110"/>
          <joint name="r_shoulder_yaw" axis="0 0 -1" range="-90 90"/>
          <inertial pos="0 0 -0.11" mass="0.5" diaginertia="0.002 0.002 0.0004"/>
          <geom name="r_upper_arm" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.03" material="robot_shell"/>
          <body name="r_forearm" pos="0 0 -0.22">
            <joint name="r_elbow" axis="0 1 0" range="-140 0"/>
            <inertial pos="0 0 -0.1" mass="0.3" diaginertia="0.001 0.001 0.0002"/>
            <geom name="r_forearm" class="hand" type="capsule" fromto="0 0 0 0 0 -0.2" size="0.025" material="robot_shell"/>
            <body name="r_hand" pos="0 0 -0.2">
              <joint name="r_wrist_prosup" axis="0 0 -1" range="-90 90"/>
              <joint name="r_wrist_pitch" axis="0 1 0" range="-95 95"/>
              <joint name="r_wrist_yaw" axis="-1 0 0" range="-45 45"/>
              <inertial pos="0 0 -0.05" mass="0.2" diaginertia="0.0004 0.0004 0.0002"/>
              <site name="r_wrist_ft" pos="0 0 0"/>
              <geom name="r_palm" class="hand" type="box" pos="0 0 -0.035" size="0.03 0.02 0.022"/>
              <!-- a magenta marker on the back of the hand, for the camera calibration routine -->
              <geom name="r_marker" class="visual" type="sphere" pos="0.032 0 -0.035" size="0.012" rgba="1 0 1 1"/>
              <site name="r_grasp" pos="0 0 -0.105" size="0.005" rgba="1 0 0 0"/>
              <body name="r_finger_a" pos="0 0 -0.06">
                <joint name="r_finger_a" class="pad" axis="0 -1 0" range="0 0.06"/>
                <geom name="r_pad_a" class="pad" type="box" pos="0 -0.012 -0.04" size="0.022 0.008 0.045"/>
                <geom name="r_back_a" class="shell" type="box" pos="0 -0.021 -0.04" size="0.022 0.001 0.045"/>
                <site name="r_touch_a" type="box" pos="0 -0.004 -0.04" size="0.023 0.004 0.046" rgba="0 0 0 0"/>
              </body>
              <body name="r_finger_b" pos="0 0 -0.06">
                <joint name="r_finger_b" class="pad" axis="0 1 0" range="0 0.06"/>
                <geom name="r_pad_b" class="pad" type="box" pos="0 0.012 -0.04" size="0.022 0.008 0.045"/>
                <geom name="r_back_b" class="shell" type="box" pos="0 0.021 -0.04" size="0.022 0.001 0.045"/>
                <site name="r_touch_b" type="box" pos="0 0.004 -0.04" size="0.023 0.004 0.046" rgba="0 0 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>

    <!-- ===== the caregiver's hand and forearm: kinematic (mocap), skin coloured ===== -->
    <body name="caregiver_hand" mocap="true" pos="1.2 0 0.35" childclass="caregiver">
      <geom name="cg_forearm" type="capsule" fromto="0.08 0 0.025 0.34 0 0.21" size="0.035" material="sleeve"/>
      <geom name="cg_palm" type="box" pos="0 0 0" size="0.05 0.045 0.016" material="skin"/>
      <geom name="cg_thumb" type="capsule" fromto="0.01 0.045 -0.005 -0.03 0.07 -0.035" size="0.011" material="skin"/>
      <geom name="cg_finger1" type="capsule" fromto="-0.05 0.03 -0.004 -0.09 0.03 -0.03" size="0.0095" material="skin"/>
      <geom name="cg_finger2" type="capsule" fromto="-0.05 0.01 -0.004 -0.095 0.01 -0.03" size="0.0095" material="skin"/>
      <geom name="cg_finger3" type="capsule" fromto="-0.05 -0.01 -0.004 -0.092 -0.01 -0.03" size="0.0095" material="skin"/>
      <geom name="cg_finger4" type="capsule" fromto="-0.045 -0.03 -0.004 -0.08 -0.03 -0.028" size="0.0085" material="skin"/>
      <site name="caregiver_grasp" pos="-0.02 0 -0.018" size="0.005" rgba="0 0 0 0"/>
    </body>
  </worldbody>

  <equality>
    <joint name="l_fingers_coupled" joint1="l_finger_b" joint2="l_finger_a" polycoef="0 1 0 0 0"/>
    <joint name="r_fingers_coupled" joint1="r_finger_b" joint2="r_finger_a" polycoef="0 1 0 0 0"/>
  </equality>

  <actuator>
    <position name="torso_yaw" joint="torso_yaw" class="robot" ctrlrange="-0.7 0.7" kp="200" forcerange="-80 80"/>
    <position name="torso_pitch" joint="torso_pitch" class="robot" ctrlrange="-0.17 0.61" kp="300" forcerange="-120 120"/>
    <position name="neck_pan" joint="neck_pan" class="robot" ctrlrange="-1.05 1.05" kp="20"/>
    <position name="neck_tilt" joint="neck_tilt" class="robot" ctrlrange="-0.35 1.05" kp="20"/>
    <position name="l_shoulder_pitch" joint="l_shoulder_pitch" class="robot" ctrlrange="-2.97 0.7" kp="120" forcerange="-40 40"/>
    <position name="l_shoulder_roll" joint="l_shoulder_roll" class="robot" ctrlrange="-0.26 1.92" kp="120" forcerange="-40 40"/>
    <position name="l_shoulder_yaw" joint="l_shoulder_yaw" class="robot" ctrlrange="-1.57 1.57" kp="60"/>
    <position name="l_elbow" joint="l_elbow" class="robot" ctrlrange="-2.44 0" kp="80"/>
    <position name="l_wrist_prosup" joint="l_wrist_prosup" class="robot" ctrlrange="-1.57 1.57" kp="20" forcerange="-8 8"/>
    <position name="l_wrist_pitch" joint="l_wrist_pitch" class="robot" ctrlrange="-1.66 1.66" kp="20" forcerange="-8 8"/>
    <position name="l_wrist_yaw" joint="l_wrist_yaw" class="robot" ctrlrange="-0.79 0.79" kp="20" forcerange="-8 8"/>
    <position name="l_hand" joint="l_finger_a" class="robot" ctrlrange="-0.04 0.06" kp="300" forcerange="-12 12"/>
    <position name="r_shoulder_pitch" joint="r_shoulder_pitch" class="robot" ctrlrange="-2.97 0.7" kp="120" forcerange="-40 40"/>
    <position name="r_shoulder_roll" joint="r_shoulder_roll" class="robot" ctrlrange="-0.26 1.92" kp="120" forcerange="-40 40"/>
    <position name="r_shoulder_yaw" joint="r_shoulder_yaw" class="robot" ctrlrange="-1.57 1.57" kp="60"/>
    <position name="r_elbow" joint="r_elbow" class="robot" ctrlrange="-2.44 0" kp="80"/>
    <position name="r_wrist_prosup" joint="r_wrist_prosup" class="robot" ctrlrange="-1.57 1.57" kp="20" forcerange="-8 8"/>
    <position name="r_wrist_pitch" joint="r_wrist_pitch" class="robot" ctrlrange="-1.66 1.66" kp="20" forcerange="-8 8"/>
    <position name="r_wrist_yaw" joint="r_wrist_yaw" class="robot" ctrlrange="-0.79 0.79" kp="20" forcerange="-8 8"/>
    <position name="r_hand" joint="r_finger_a" class="robot" ctrlrange="-0.04 0.06" kp="300" forcerange="-12 12"/>
  </actuator>

  <sensor>
    <force name="l_wrist_force" site="l_wrist_ft"/>
    <torque name="l_wrist_torque" site="l_wrist_ft"/>
    <touch name="l_touch_a" site="l_touch_a"/>
    <touch name="l_touch_b" site="l_touch_b"/>
    <force name="r_wrist_force" site="r_wrist_ft"/>
    <torque name="r_wrist_torque" site="r_wrist_ft"/>
    <touch name="r_touch_a" site="r_touch_a"/>
    <touch name="r_touch_b" site="r_touch_b"/>
  </sensor>

</mujoco>
