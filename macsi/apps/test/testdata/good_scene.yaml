# Two toys on the table, the car on the storage shelf.
seed: 3
objects:
  - {id: red_bear, position: [0.33, 0.1], yaw_deg: -20, side: sitting}
  - {id: cubes, position: [0.38, -0.12], yaw_deg: 30, side: flat_front}
  - {id: yellow_car}
camera: {width: 320, height: 240, noise: false}
