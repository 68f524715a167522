# The paper's ablation (issue 8): the original 2-D detector, the paper's system with depth_lsd, the same
# with depth_sfm, and the oracle upper bound (ground-truth depth and poses), on every trailsim scenario
# (300 frames = 6 s of flight at 640x480, world seed 1) and, 2-D only, on the real photos of
# ../shared/data/trail_images (hovering photo sequences; skipped with a message when absent). 5 seeds.
#   trailscope eval configs/eval/paper_ablation.yaml --output out/eval/paper_ablation --jobs 2
# How long it takes here: README.md, "Evaluation".
trailscope_eval: 1
sequences:
  - { scenario: straight, seed: 1, frames: 300, size: 640x480 }
  - { scenario: curved, seed: 1, frames: 300, size: 640x480 }
  - { scenario: fork, seed: 1, frames: 300, size: 640x480 }
  - { scenario: distractors, seed: 1, frames: 300, size: 640x480 }
  - { scenario: slope, seed: 1, frames: 300, size: 640x480 }
  - { scenario: dark, seed: 1, frames: 300, size: 640x480 }
  # Real photos: no depth, poses or ground truth beyond the trail mask, so 2-D configs only.
  - { name: photo_trail_0, photo: ../../../shared/data/trail_images/trail_0.jpg,
      mask: ../../../shared/data/trail_images/trail_0_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_1, photo: ../../../shared/data/trail_images/trail_1.jpg,
      mask: ../../../shared/data/trail_images/trail_1_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_2, photo: ../../../shared/data/trail_images/trail_2.jpg,
      mask: ../../../shared/data/trail_images/trail_2_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_3, photo: ../../../shared/data/trail_images/trail_3.jpg,
      mask: ../../../shared/data/trail_images/trail_3_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_4, photo: ../../../shared/data/trail_images/trail_4.jpg,
      mask: ../../../shared/data/trail_images/trail_4_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_5, photo: ../../../shared/data/trail_images/trail_5.jpg,
      mask: ../../../shared/data/trail_images/trail_5_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_6, photo: ../../../shared/data/trail_images/trail_6.jpg,
      mask: ../../../shared/data/trail_images/trail_6_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_7, photo: ../../../shared/data/trail_images/trail_7.jpg,
      mask: ../../../shared/data/trail_images/trail_7_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_trail_8, photo: ../../../shared/data/trail_images/trail_8.jpg,
      mask: ../../../shared/data/trail_images/trail_8_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_rot_c, photo: ../../../shared/data/trail_images/rot_c.jpg,
      mask: ../../../shared/data/trail_images/rot_c_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_rot_l, photo: ../../../shared/data/trail_images/rot_l.jpg,
      mask: ../../../shared/data/trail_images/rot_l_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_rot_r, photo: ../../../shared/data/trail_images/rot_r.jpg,
      mask: ../../../shared/data/trail_images/rot_r_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_tran_l, photo: ../../../shared/data/trail_images/tran_l.jpg,
      mask: ../../../shared/data/trail_images/tran_l_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
  - { name: photo_tran_r, photo: ../../../shared/data/trail_images/tran_r.jpg,
      mask: ../../../shared/data/trail_images/tran_r_trail.png, frames: 100, size: 640x480,
      optional: true, configs: [original_detector] }
configs:
  - { name: original_detector, path: ../original_detector.yaml }
  - { name: paper_lsd, path: ../paper.yaml }
  - { name: paper_sfm, path: ../sfm.yaml }
  - { name: oracle, path: ../oracle.yaml }
seeds: [1, 2, 3, 4, 5]
keyframe_mode: every_n   # every 10th frame, the same frames for every config (the paper scores keyframes)
keyframe_every: 10
cache: ../../out/eval/cache
