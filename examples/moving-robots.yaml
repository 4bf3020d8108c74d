name: moving-robots
description: two robots crossing the way to a rolling ball, seen by a noisy, late camera (pfnav simulate)
start: [0.15, 0.65, 0]
goal: [1.0, 0.4]
goal_velocity: [0.1, 0.5]        # m/s: the ball rolls up the field...
goal_deceleration: 0.3           # ...slowing by 0.3 m/s each second
obstacles:
  - {center: [0.6, 1.15], velocity: [0.0, -0.8]}   # coming down across the way
  - {center: [0.9, 0.15], velocity: [-0.2, 0.6]}
  - [1.3, 1.1]                                       # a post that stands still
sim: {rate_hz: 60, time_limit_s: 10, noise_m: 0.002, delay_ticks: 2}
