# Three defenders in front of the ball, the field's walls repelling too.
name: penalty-area
description: a defender straight in the way (the paper's method is trapped), walls on
start: [0.75, 0.3, 90]
goal: [0.75, 1.15]
obstacles:
  - {center: [0.65, 0.85]}
  - {center: [0.85, 0.85], angle_deg: 20}
  - {center: [0.75, 0.65]}
field: {size: [1.5, 1.3], walls: {eta: 0.5, d0: 0.08}}
