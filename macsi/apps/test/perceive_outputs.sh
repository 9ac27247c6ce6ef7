#!/usr/bin/env bash
# Runs `macsi perceive` and checks its outputs: entities.jsonl has FRAMES lines (or at least one
# when FRAMES is 0), and masks/ and annotated/ one PNG per line, plus summary.json; a scenario's
# outcome.json must say it succeeded.
# Usage: perceive_outputs.sh OUT_DIR FRAMES MACSI [ARGS...]   (--out OUT_DIR is added)
set -u
out=$1; frames=$2; shift 2
rm -rf "$out"
"$@" --out "$out" > /dev/null || { echo "perceive failed (exit $?): $*"; exit 1; }
lines=$(grep -c . "$out/entities.jsonl")
if [ "$frames" -gt 0 ] && [ "$lines" -ne "$frames" ]; then echo "entities.jsonl: $lines lines, expected $frames"; exit 1; fi
if [ "$lines" -lt 1 ]; then echo "entities.jsonl is empty"; exit 1; fi
for d in masks annotated; do
  n=$(find "$out/$d" -name '*.png' | wc -l)
  if [ "$n" -ne "$lines" ]; then echo "$d/: $n images for $lines frames"; exit 1; fi
done
[ -s "$out/summary.json" ] || { echo "no summary.json"; exit 1; }
grep -q '"entities":\[{' "$out/entities.jsonl" || { echo "no frame has an entity"; exit 1; }
if [ -f "$out/outcome.json" ] && ! grep -q '"success": true' "$out/outcome.json"; then
  echo "scenario failed: $(grep '"message"' "$out/outcome.json" | head -1)"; exit 1
fi
echo "ok: $lines frames in $out"
