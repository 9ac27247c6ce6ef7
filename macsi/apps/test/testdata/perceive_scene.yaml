# A small scene for `macsi perceive --source sim:`: a can standing on the table, a box on the shelf.
seed: 2
objects:
  - {id: blue_soda_can, position: [0.36, -0.05], side: upright}
  - {id: green_box}
camera: {width: 320, height: 240, fps: 30}
