# The object catalogue: the 14 toys of the paper's Fig. 8 (Ivaldi et al. 2014), built from
# MuJoCo primitives. Ids are canonical everywhere (CLI, configs, results).
#
# Each resting side is the rotation (axis x y z, angle in degrees) that takes the object from its
# canonical pose (as modelled in objects/<id>.xml, standing on z = 0) to that side; a placement
# then rotates it about the vertical by its yaw. `random: true` means any orientation (spheres).
# `footprint_m` is the radius of the circle the object covers on the table in any of its sides,
# used to reject overlapping placements.
objects:
  - id: gray_dog
    name: gray dog
    file: objects/gray_dog.xml
    footprint_m: 0.12
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: left_flank_up, axis_angle: [1, 0, 0, 90]}
      - {name: right_flank_up, axis_angle: [1, 0, 0, -90]}
  - id: green_box
    name: green box
    file: objects/green_box.xml
    footprint_m: 0.08
    sides:
      - {name: flat, axis_angle: [0, 0, 1, 0]}
      - {name: on_long_side, axis_angle: [1, 0, 0, 90]}
      - {name: on_end, axis_angle: [0, 1, 0, 90]}
  - id: blue_soda_can
    name: blue soda can
    file: objects/blue_soda_can.xml
    footprint_m: 0.07
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: lying, axis_angle: [1, 0, 0, 90]}
  - id: blue_ball
    name: blue ball
    file: objects/blue_ball.xml
    footprint_m: 0.05
    sides:
      - {name: any, axis_angle: [0, 0, 1, 0], random: true}
  - id: red_bear
    name: red bear
    file: objects/red_bear.xml
    footprint_m: 0.1
    sides:
      - {name: sitting, axis_angle: [0, 0, 1, 0]}
      - {name: on_front, axis_angle: [0, 1, 0, 90]}
  - id: blue_octopus
    name: blue octopus
    file: objects/blue_octopus.xml
    footprint_m: 0.1
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: upside_down, axis_angle: [1, 0, 0, 180]}
  - id: white_bottle
    name: white bottle
    file: objects/white_bottle.xml
    footprint_m: 0.1
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: lying, axis_angle: [1, 0, 0, 90]}
  - id: violet_sphere
    name: blue/violet sphere
    file: objects/violet_sphere.xml
    footprint_m: 0.06
    sides:
      - {name: any, axis_angle: [0, 0, 1, 0], random: true}
  - id: chicken
    name: chicken
    file: objects/chicken.xml
    footprint_m: 0.09
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: on_side, axis_angle: [1, 0, 0, 90]}
  - id: red_soda_can
    name: red soda can
    file: objects/red_soda_can.xml
    footprint_m: 0.07
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: lying, axis_angle: [1, 0, 0, 90]}
  - id: yellow_train
    name: yellow train
    file: objects/yellow_train.xml
    footprint_m: 0.1
    sides:
      - {name: on_wheels, axis_angle: [0, 0, 1, 0]}
      - {name: on_side, axis_angle: [1, 0, 0, 90]}
  - id: cow
    name: cow
    file: objects/cow.xml
    footprint_m: 0.12
    sides:
      - {name: upright, axis_angle: [0, 0, 1, 0]}
      - {name: left_flank_up, axis_angle: [1, 0, 0, 90]}
      - {name: right_flank_up, axis_angle: [1, 0, 0, -90]}
  - id: yellow_car
    name: yellow car
    file: objects/yellow_car.xml
    footprint_m: 0.08
    sides:
      - {name: on_wheels, axis_angle: [0, 0, 1, 0]}
      - {name: on_side, axis_angle: [1, 0, 0, 90]}
      - {name: upside_down, axis_angle: [1, 0, 0, 180]}
  - id: cubes
    name: patchwork of four cubes
    file: objects/cubes.xml
    footprint_m: 0.09
    sides:
      - {name: standing, axis_angle: [0, 0, 1, 0]}
      - {name: flat_front, axis_angle: [1, 0, 0, 90]}
      - {name: flat_back, axis_angle: [1, 0, 0, -90]}
      - {name: on_end, axis_angle: [0, 1, 0, 90]}
