%YAML:1.0
---
fx: 525.
fy: 525.
cx: 319.5
cy: 239.5
depth_scale: 1000.
