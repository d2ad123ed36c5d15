%YAML:1.0
fx: [1, 2]
fy: {a: 1}
cx: 1.
cy: 1.
depth_scale: 1.
