%YAML:1.0
---
# The overhead camera of configs/camera_demo.yaml (OpenCV FileStorage format, read by
# sensor.virtual_camera, sensor.opencv_camera and percept.vision): a 640x480 pinhole
# camera 1.3 m above the table top (the robot's base frame: z = 0 is the table top),
# over the table's centre, looking straight down, the image's top toward the person.
# base_from_camera is the camera's pose in the base frame (camera axes: x to the image's
# right, y down the image, z along the view).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
base_from_camera: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., -1., 0., 0.5,
           -1., 0., 0., 0.,
           0., 0., -1., 1.3,
           0., 0., 0., 1. ]
