# The smallest distributed run: the memory node and a client that writes and reads back
# entities through it. `macsi launch macsi/middleware/launch/memory_demo.yaml`
# Logs: macsi/middleware/launch/logs/<name>.log (relative to this file; change log_dir to move them).
log_dir: ../../../out/launch_memory_demo/logs
stop_timeout_s: 5
processes:
  - name: memory
    node: memory
    config: memory.yaml
    on_exit: restart
  - name: probe
    node: memory_probe
    config: probe.yaml
    delay_s: 0.5
