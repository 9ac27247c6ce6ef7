# The memory node of curiosity.yaml.
memory:
  database: ../../../out/launch_curiosity/memory.db   # relative to this file
