%YAML:1.0
fx: 525.
fy: 525.
cx: 319.5
