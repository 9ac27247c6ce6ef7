# `macsi node memory --config memory.yaml`
middleware:
  domain_id: 0          # MACSI_DOMAIN_ID overrides it
memory:
  database: ../../../out/launch_memory_demo/memory.db   # relative to this file
