%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 610, 0., 322.5, 0., 612, 238, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.20999999999999999, 0.065000000000000002, 0.00080000000000000004, -0.00040000000000000002, 0 ]
distortion_model: plumb_bob
