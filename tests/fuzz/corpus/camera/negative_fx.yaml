%YAML:1.0
fx: -1.
fy: 525.
cx: 1.
cy: 1.
depth_scale: 1000.
