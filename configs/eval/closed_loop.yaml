# Issue 21's closed-loop evaluation, world seeds 1-5 (tuned on): every trailsim
# scenario flown 100 m at 320x240 by paper.yaml, oracle.yaml, original_detector.yaml and detector_2d.yaml,
# beside the no-detector baseline (fly straight ahead); the configs' own graph seed (7).
#   trailscope eval configs/eval/closed_loop.yaml --output out/eval/closed_loop --jobs 2
# Runs outside CI (a 100 m paper.yaml flight takes 1.5-7 min on the 2 shared cores):
# docs/notes/2026-12-22-closed-loop-2.md.
trailscope_eval: 1
flights:
  - fly: { scenario: curved, seed: 1, length_m: 100 }
  - fly: { scenario: curved, seed: 2, length_m: 100 }
  - fly: { scenario: curved, seed: 3, length_m: 100 }
  - fly: { scenario: curved, seed: 4, length_m: 100 }
  - fly: { scenario: curved, seed: 5, length_m: 100 }
  - fly: { scenario: fork, seed: 1, length_m: 100 }
  - fly: { scenario: fork, seed: 2, length_m: 100 }
  - fly: { scenario: fork, seed: 3, length_m: 100 }
  - fly: { scenario: fork, seed: 4, length_m: 100 }
  - fly: { scenario: fork, seed: 5, length_m: 100 }
  - fly: { scenario: dark, seed: 1, length_m: 100 }
  - fly: { scenario: dark, seed: 2, length_m: 100 }
  - fly: { scenario: dark, seed: 3, length_m: 100 }
  - fly: { scenario: dark, seed: 4, length_m: 100 }
  - fly: { scenario: dark, seed: 5, length_m: 100 }
  - fly: { scenario: distractors, seed: 1, length_m: 100 }
  - fly: { scenario: distractors, seed: 2, length_m: 100 }
  - fly: { scenario: distractors, seed: 3, length_m: 100 }
  - fly: { scenario: distractors, seed: 4, length_m: 100 }
  - fly: { scenario: distractors, seed: 5, length_m: 100 }
  - fly: { scenario: wander, seed: 1, length_m: 100 }
  - fly: { scenario: wander, seed: 2, length_m: 100 }
  - fly: { scenario: wander, seed: 3, length_m: 100 }
  - fly: { scenario: wander, seed: 4, length_m: 100 }
  - fly: { scenario: wander, seed: 5, length_m: 100 }
  - fly: { scenario: litter, seed: 1, length_m: 100 }
  - fly: { scenario: litter, seed: 2, length_m: 100 }
  - fly: { scenario: litter, seed: 3, length_m: 100 }
  - fly: { scenario: litter, seed: 4, length_m: 100 }
  - fly: { scenario: litter, seed: 5, length_m: 100 }
configs:
  - { name: paper, path: ../paper.yaml }
  - { name: oracle, path: ../oracle.yaml }
  - { name: original_detector, path: ../original_detector.yaml }
  - { name: detector_2d, path: ../detector_2d.yaml }
baselines:
  - { name: straight, path: ../fly_straight.yaml }
