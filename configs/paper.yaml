# The paper's system (Silva, Mendonça, Santana): LSD-style semi-dense monocular SLAM -> ground plane and
# obstacles (PCL) -> the trail detector (contrast-wedge model; model: paper = the saliency swarm with 3-D modulation) -> the validator.
#   trailscope run configs/paper.yaml --input SEQUENCE [--camera CAMERA.yaml] --output OUT
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: depth
    # To swap the depth source, change this plugin: line and the params: block below (the node's
    # own parameters) and nothing else: depth_sfm with no params (configs/sfm.yaml), depth_oracle
    # with { ground_truth: "${input}", density: dense, keyframe_every: 10 } (configs/oracle.yaml).
    plugin: depth_lsd
    # two_view rather than LSD-SLAM's random-depth start (the node's default): the random start does
    # poorly in this forward flight; two_view (essential-matrix and homography motions, chosen by
    # stereo match ratio) tracks it with a ground plane on nearly every frame
    # (docs/notes/2026-12-14-integration-measurements.md).
    # Compare with --set depth.initialization=random.
    params: { initialization: two_view }
    # --realtime: at most 25 frames (0.5 s at 50 fps) wait for the depth source; the oldest gives
    # way, counted in its dropped. Tracking takes a few ms a frame and catches up, but frames come
    # in bursts longer than 4 (the start, when every node makes its first call at once; load
    # spikes): docs/notes/2026-12-22-realtime-depth.md. Replay keeps every frame.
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
