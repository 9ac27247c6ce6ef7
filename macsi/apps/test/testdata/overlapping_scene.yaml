objects:
  - {id: red_bear, position: [0.35, 0.0]}
  - {id: cubes, position: [0.37, 0.02]}
