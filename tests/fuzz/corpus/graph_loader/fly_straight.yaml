# The no-detector baseline of closed-loop flights (issue 21): no detector, so `trailscope fly` adds a
# controller that flies straight ahead at cruise speed. Only meaningful with `trailscope fly`.
#   trailscope fly configs/fly_straight.yaml --scenario curved --seed 1 --length 100 --output OUT
trailscope: 1
seed: 7
nodes:
  - id: video
    plugin: source_video
  - id: out
    plugin: sink_run
    inputs: { frames: video/frames }
