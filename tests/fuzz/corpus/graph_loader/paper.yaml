# The paper's system (Silva, Mendonça, Santana): LSD-style semi-dense monocular SLAM -> ground plane and
# obstacles (PCL) -> the trail detector (contrast-wedge model; model: paper = the saliency swarm with 3-D modulation) -> the validator.
#   trailscope run configs/paper.yaml --input SEQUENCE [--camera CAMERA.yaml] --output OUT
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: depth
    plugin: depth_lsd             # swap for depth_sfm (configs/sfm.yaml); nothing else changes
    # two_view rather than LSD-SLAM's random-depth start (the node's default): the random start does
    # poorly in this forward flight; two_view (essential-matrix and homography motions, chosen by
    # stereo match ratio) tracks it with a ground plane on nearly every frame
    # (docs/notes/2026-12-14-integration-measurements.md).
    # Compare with --set depth.initialization=random.
    params: { initialization: two_view }
    # --realtime: at most 4 frames wait for the depth source (the oldest gives way, counted in its
    # dropped), so its poses and keyframes lag by at most 4 calls. Replay keeps every frame.
    inputs: { frames: { from: video/frames, queue_size: 4 } }
  - id: ground
    plugin: ground_ransac
    inputs: { frames: video/frames, keyframes: depth/keyframes, poses: depth/poses }
  - id: detector
    plugin: detector_swarm
    inputs:
      frames: video/frames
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
