# Experiment III-B distributed: the episodic memory, the sim (world, robot body and actions,
# caregiver), perception and curiosity as processes over DDS, and the conductor running the
# experiment loop step by step. The run folder gets the same result.json as
# `macsi experiment curiosity` with the same settings (but wall time and paths).
#   macsi launch macsi/middleware/launch/curiosity.yaml
# Logs: out/launch_curiosity/logs/<name>.log; results: out/launch_curiosity/run/ (relative to
# the repository). Ctrl-C stops every process; `resume: true` in curiosity_conductor.yaml
# continues the run from its last completed step.
log_dir: ../../../out/launch_curiosity/logs
stop_timeout_s: 20      # the conductor stops at its next call (an evaluation may take a while)
processes:
  # the modules wait for calls; if one dies the conductor reports it and the launch stops
  - {name: memory, node: memory, config: curiosity_memory.yaml, on_exit: ignore}
  - {name: sim, node: sim, on_exit: ignore}
  - {name: perception, node: perception, on_exit: ignore}
  - {name: curiosity, node: curiosity, on_exit: ignore}
  # its end (run complete, stopped, or a module gone) stops the others
  - {name: conductor, node: conductor, config: curiosity_conductor.yaml, delay_s: 0.5}
