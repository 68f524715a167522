# Baseline (issue 14): the brightest vertical band of the lower half of the image as the trail.
# Not a detector to improve: a scenario on which it scores well cannot tell a trail detector from a
# brightness guess (plugins/detector_brightband/README.md).
#   trailscope run configs/brightband.yaml --input SEQUENCE --output OUT --save-masks
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: detector
    plugin: detector_brightband
    inputs: { frames: video/frames }
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames, trail: detector/trail }
