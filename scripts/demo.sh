#!/usr/bin/env bash
# The main job of `make demo`: builds the five objects of the paper's experiment III-B on the
# simulated table, renders them from the overhead RGB-D sensor and the robot's head camera, and
# writes a short report. Usage: scripts/demo.sh MACSI_BINARY OUT_DIR
set -euo pipefail
macsi=${1:-build/bin/macsi}
out=${2:-out/demo}
objects=gray_dog,violet_sphere,red_bear,yellow_car,cubes
mkdir -p "$out"
"$macsi" render --objects "$objects" --seed 1 --random-sides --out "$out/overhead"
"$macsi" render --objects "$objects" --seed 1 --random-sides --camera head --out "$out/head"
"$macsi" catalogue > "$out/catalogue.txt"
cat > "$out/report.md" <<MD
# macsi demo: the simulated table of experiment III-B

The five objects of the paper's experiment III-B ($objects) on the table in front of the
simulated humanoid, with random resting sides (seed 1).

| overhead RGB-D sensor (colour) | overhead depth (false colour) | robot's head camera |
|---|---|---|
| ![](overhead/rgb.png) | ![](overhead/depth_vis.png) | ![](head/rgb.png) |

Depth is metric (\`depth.png\`: 16-bit millimetres, 0 = no depth) with Kinect-like noise; the
camera's intrinsics and pose in the robot frame are in \`camera.json\`. The scene that was built
is in \`overhead/scene.yaml\` (rebuild it with \`macsi render --scene overhead/scene.yaml\`).

Object catalogue (\`macsi catalogue\`):

\`\`\`
$(cat "$out/catalogue.txt")
\`\`\`
MD
echo "demo: wrote $out/report.md"
