%YAML:1.0
fx: 500
fy: 501
cx: 320
cy: 240
depth_scale: 5000
