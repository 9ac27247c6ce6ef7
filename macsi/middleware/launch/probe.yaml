# `macsi node memory_probe --config probe.yaml`
node:
  required_peers: [memory]
  on_peer_death: wait    # or stop
memory_probe:
  entities: 20
