#!/usr/bin/env bash
# The long acceptance measurements of issues 4-7 (whole graphs on trailsim, scored against ground
# truth). Not part of the test suite. Sequences are cached in build/integration_cache, runs are in
# build/integration_runs. Usage: scripts/measure_integration.sh [FRAMES] [W] [H] [SEEDS]
#   defaults: 600 frames, 640x480, 5 seeds (the issues' setting); e.g. 300 320 240 5 for a quick look.
set -euo pipefail
cd "$(dirname "$0")/.."
F=${1:-600}; W=${2:-640}; H=${3:-480}; S=${4:-5}
M=build/tools/diagnostics/trailscope_integration_measure
cmake --build build -j2 --target trailscope_integration_measure >/dev/null
for sc in straight curved fork; do $M detector $sc "$F" "$S" "$W" "$H"; done
$M oracle curved "$F" "$W" "$H"
$M oracle curved "$F" "$W" "$H" depth.noise_sigma=0.02
$M oracle curved "$F" "$W" "$H" depth.density=semi_dense
$M oracle curved "$F" "$W" "$H" depth.density=sparse
$M oracle curved "$F" "$W" "$H" depth.scale=0 depth.origin_at_first_frame=true
$M distractors "$F" "$S" "$W" "$H" configs/original_detector.yaml configs/oracle.yaml configs/paper.yaml
for c in configs/paper.yaml configs/sfm.yaml; do
  for sc in curved slope; do $M slam "$c" $sc "$F" "$W" "$H"; done
done
$M photos
