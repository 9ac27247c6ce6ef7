# The conductor of curiosity.yaml: runs experiment III-B's loop over the module processes.
node:
  required_peers: [sim, perception, curiosity, memory]
  on_peer_death: stop      # a module that dies stops the run (exit 3), naming it
conductor:
  out: ../../../out/launch_curiosity/run   # the run folder, relative to this file
  # experiment: my_experiment.yaml          # an experiment config file (macsi experiment --config)
  strategy: sgim             # sgim | random
  teacher: unbiased          # unbiased | biased
  seed: 1
  steps: 10                  # the paper's runs: 75
  # objects: [gray_dog, violet_sphere, red_bear, yellow_car, cubes]
  # evaldb: ../../../out/evaldb   # default: <out>/evaldb, recorded when absent
  resume: true               # continue the run in out if there is one
  plots: true
  wait_s: 60                 # for the module processes to come up, s
