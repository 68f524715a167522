# A quick check of `trailscope eval` (about a minute here, see README.md "Evaluation"):
# two short rendered sequences, the 2-D detector against the oracle-aided one, two seeds.
#   trailscope eval configs/eval/smoke.yaml --output out/eval/smoke
trailscope_eval: 1
sequences:
  - { scenario: straight, seed: 1, frames: 60, size: 320x240 }
  - { scenario: distractors, seed: 2, frames: 60, size: 320x240 }
configs:
  - { name: original_detector, path: ../original_detector.yaml }
  - { name: oracle, path: ../oracle.yaml }
seeds: [1, 2]
keyframe_mode: every_n   # the same frames for both configs (every 10th)
keyframe_every: 10
cache: ../../out/eval/cache   # rendered sequences are reused across evaluations
