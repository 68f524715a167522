image_width: 320
image_height: 240
camera_matrix: {rows: 3, cols: 3, data: [250, 0, 160, 0, 250, 120, 0, 0, 1]}
distortion_coefficients: [0.1, -0.02, 0, 0, 0]
