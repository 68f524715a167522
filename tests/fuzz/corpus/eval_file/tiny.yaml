# The smallest useful evaluation (≈ 15 s on 2 cores): two rendered sequences of 30 frames, the 2-D
# detector against the oracle-aided one, two seeds. The local Slurm cluster test runs it on both
# executors and compares the reports; it is also a quick first job on a new cluster:
#   trailscope eval configs/eval/tiny.yaml --executor slurm --output /shared/me/eval/tiny
# No cache: key: the sequences are rendered into <output>/sequences (on Slurm, by the render array).
trailscope_eval: 1
sequences:
  - { scenario: straight, seed: 1, frames: 30, size: 320x240 }
  - { scenario: distractors, seed: 2, frames: 30, size: 320x240 }
configs:
  - { name: original_detector, path: ../original_detector.yaml }
  - { name: oracle, path: ../oracle.yaml }
seeds: [1, 2]
keyframe_mode: every_n
keyframe_every: 10
