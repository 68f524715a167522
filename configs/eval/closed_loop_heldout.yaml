# Issue 21's closed-loop evaluation, held-out world seeds 30-34 (report only, never tune on them): every trailsim
# scenario flown 100 m at 320x240 by paper.yaml, oracle.yaml, original_detector.yaml and detector_2d.yaml,
# beside the no-detector baseline (fly straight ahead); the configs' own graph seed (7).
#   trailscope eval configs/eval/closed_loop_heldout.yaml --output out/eval/closed_loop_heldout --jobs 2
# Runs outside CI (a 100 m paper.yaml flight takes 1.5-7 min on the 2 shared cores):
# docs/notes/2026-12-22-closed-loop-2.md.
trailscope_eval: 1
flights:
  - fly: { scenario: curved, seed: 30, length_m: 100 }
  - fly: { scenario: curved, seed: 31, length_m: 100 }
  - fly: { scenario: curved, seed: 32, length_m: 100 }
  - fly: { scenario: curved, seed: 33, length_m: 100 }
  - fly: { scenario: curved, seed: 34, length_m: 100 }
  - fly: { scenario: fork, seed: 30, length_m: 100 }
  - fly: { scenario: fork, seed: 31, length_m: 100 }
  - fly: { scenario: fork, seed: 32, length_m: 100 }
  - fly: { scenario: fork, seed: 33, length_m: 100 }
  - fly: { scenario: fork, seed: 34, length_m: 100 }
  - fly: { scenario: dark, seed: 30, length_m: 100 }
  - fly: { scenario: dark, seed: 31, length_m: 100 }
  - fly: { scenario: dark, seed: 32, length_m: 100 }
  - fly: { scenario: dark, seed: 33, length_m: 100 }
  - fly: { scenario: dark, seed: 34, length_m: 100 }
  - fly: { scenario: distractors, seed: 30, length_m: 100 }
  - fly: { scenario: distractors, seed: 31, length_m: 100 }
  - fly: { scenario: distractors, seed: 32, length_m: 100 }
  - fly: { scenario: distractors, seed: 33, length_m: 100 }
  - fly: { scenario: distractors, seed: 34, length_m: 100 }
  - fly: { scenario: wander, seed: 30, length_m: 100 }
  - fly: { scenario: wander, seed: 31, length_m: 100 }
  - fly: { scenario: wander, seed: 32, length_m: 100 }
  - fly: { scenario: wander, seed: 33, length_m: 100 }
  - fly: { scenario: wander, seed: 34, length_m: 100 }
  - fly: { scenario: litter, seed: 30, length_m: 100 }
  - fly: { scenario: litter, seed: 31, length_m: 100 }
  - fly: { scenario: litter, seed: 32, length_m: 100 }
  - fly: { scenario: litter, seed: 33, length_m: 100 }
  - fly: { scenario: litter, seed: 34, length_m: 100 }
configs:
  - { name: paper, path: ../paper.yaml }
  - { name: oracle, path: ../oracle.yaml }
  - { name: original_detector, path: ../original_detector.yaml }
  - { name: detector_2d, path: ../detector_2d.yaml }
baselines:
  - { name: straight, path: ../fly_straight.yaml }
