# The template plugin in a graph: trailscope run graph.yaml --plugin-path build --input <frames folder>
trailscope: 1
seed: 1
nodes:
  - id: video
    plugin: source_video
  - id: detector
    plugin: brightest_column
    params: { band_fraction: 0.25 }
    inputs: { frames: video/frames }
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames, trail: detector/trail }
