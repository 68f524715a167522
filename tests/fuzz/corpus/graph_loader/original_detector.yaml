# The original 2-D detector (Santana et al. 2013): saliency, ant swarm, motion-compensated neural field
# (detector_swarm model: paper, exactly as at 977c90b). The paper's baseline: reported, not a target.
#   trailscope run configs/original_detector.yaml --input SEQUENCE --output OUT
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: detector
    plugin: detector_swarm
    params: { model: paper, use_3d: false }
    inputs: { frames: video/frames }
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames, trail: detector/trail }
