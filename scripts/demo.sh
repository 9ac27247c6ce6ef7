#!/usr/bin/env bash
# The main job of `make demo`: experiment III-B of Ivaldi et al. (2014) — SGIM-ACTS curiosity vs
# random choice, with an unbiased and a biased caregiver — run as the 2x2 design over a few seeds
# on all cores, aggregated into out/demo/report.md with the paper's figures beside ours.
# Usage: scripts/demo.sh MACSI_BINARY OUT_DIR
# Environment: MACSI_DEMO_SEEDS (default 2; the full study uses 10), MACSI_DEMO_STEPS (default 75).
set -euo pipefail
macsi=${1:-build/bin/macsi}
out=${2:-out/demo}
seeds=${MACSI_DEMO_SEEDS:-2}
steps=${MACSI_DEMO_STEPS:-75}
mkdir -p "$out"
# the design skips finished runs and resumes interrupted ones: rerunning continues a stopped demo
"$macsi" experiment curiosity --all-conditions --seeds "$seeds" --steps "$steps" --out "$out/design"
"$macsi" render --objects gray_dog,violet_sphere,red_bear,yellow_car,cubes --seed 1 --random-sides \
  --out "$out/table" > /dev/null
{
  echo "# macsi demo: experiment III-B (curiosity vs random, unbiased vs biased teacher)"
  echo
  echo "The five objects of the experiment on the simulated table, seen by the robot's RGB-D sensor:"
  echo
  echo "| colour | depth |"
  echo "|---|---|"
  echo "| ![](table/rgb.png) | ![](table/depth_vis.png) |"
  echo
  echo "The 2x2 design over $seeds seed(s) per condition, $steps decision steps per run"
  echo "(per-run results, figures and reports under \`design/\`):"
  echo
  sed -e 's#](\([^h/][^)]*\))#](design/\1)#g' -e 's/^#/##/' "$out/design/report.md"
} > "$out/report.md"
echo "demo: wrote $out/report.md"
