# The same scalpel with no free-motion damping (B = 0): Table 1's condition.
environment:
  model: scalpel_skin
  scalpel_skin:
    free_damping_nspm: 0.0
