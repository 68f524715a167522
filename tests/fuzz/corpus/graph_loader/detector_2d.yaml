# The default trail detector without 3-D: detector_swarm's contrast-wedge model (docs/detection.md)
#   trailscope run configs/detector_2d.yaml --input SEQUENCE --output OUT
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: detector
    plugin: detector_swarm
    params: { use_3d: false }
    inputs: { frames: video/frames }
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames, trail: detector/trail }
