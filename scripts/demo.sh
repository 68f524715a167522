#!/usr/bin/env bash
# make demo: generate the bundled sample (a trailsim sequence with a fixed seed) when it is not there,
# run the demo graph on it, and say where the outputs are.
set -euo pipefail
build=$1 config=$2 sample=$3 out=$4
bin="$build/bin"
if [ ! -x "$bin/trailscope" ]; then echo "demo: $bin/trailscope is not built" >&2; exit 1; fi
if [ -x "$bin/trailscope-sim" ]; then
  if [ ! -f "$sample/times.txt" ]; then
    echo "demo: rendering the sample sequence into $sample"
    "$bin/trailscope-sim" --scenario distractors --frames 300 --seed 1 --size 640x480 --output "$sample"
  fi
  input="$sample"
else
  echo "demo: trailscope-sim is not built yet; nothing to render a sample with" >&2
  exit 1
fi
rm -rf "$out"
"$bin/trailscope" run "$config" --input "$input" --output "$out" --save-masks
echo
echo "demo outputs are in $out:"
ls -1 "$out"
