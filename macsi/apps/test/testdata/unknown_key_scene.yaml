objects:
  - {id: red_bear, position: [0.35, 0.0], colour: red}
