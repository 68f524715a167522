# The paper's pipeline with ground-truth depth and poses (depth_oracle) in place of SLAM: the ablation's
# upper bound. Not monocular: it needs a sequence with ground truth (trailsim's depth/ and groundtruth.txt).
#   trailscope run configs/oracle.yaml --input TRAILSIM_SEQUENCE --output OUT
# Only the depth node's plugin: line and its params: block differ from configs/paper.yaml.
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: depth
    plugin: depth_oracle
    params: { ground_truth: "${input}", density: dense, keyframe_every: 10 }
    # As in paper.yaml (only --realtime uses the queue: at most 25 frames wait for the depth node).
    inputs: { frames: { from: video/frames, queue_size: 25 } }
  - id: ground
    plugin: ground_ransac
    inputs: { frames: video/frames, keyframes: depth/keyframes, poses: depth/poses }
  - id: detector
    plugin: detector_swarm
    inputs:
      # --realtime: 64 frames may wait for the detector: its first call is slow (0.2 s in replay,
      # 0.7-1.4 s at load 8-12; later calls a few ms), and a 16-frame queue dropped frames 1-8
      # then: docs/notes/2026-12-22-realtime-sfm.md. Replay keeps every frame.
      frames: { from: video/frames, queue_size: 64 }
      # latest_before, not exact: the detector uses poses only with trigger: keyframes, and with exact
      # it would wait for the depth branch in --realtime. In replay the depth source has emitted this
      # frame's pose before the detector runs, so it is the same pose exact would give.
      poses: { from: depth/poses, sync: latest_before }
      obstacles: { from: ground/obstacles, sync: latest_before, max_age_ms: 2000 }
      ground: { from: ground/ground, sync: latest_before, max_age_ms: 2000 }
  - id: validator
    plugin: validator
    inputs:
      trail: detector/trail
      frames: video/frames
      obstacles: { from: ground/obstacles, sync: latest_before, max_age_ms: 2000 }
      ground: { from: ground/ground, sync: latest_before, max_age_ms: 2000 }
  - id: out
    plugin: sink_run
    inputs:
      frames: video/frames
      trail: detector/trail
      validation: validator/validation
      poses: depth/poses
      keyframes: depth/keyframes
      clouds: ground/clouds
      ground: { from: ground/ground, sync: latest_before }
      obstacles: { from: ground/obstacles, sync: latest_before }
