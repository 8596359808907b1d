# A long task for soak runs and footprint measurements: the three-round rectangle, a hundred times over.
rounds: 300
max_duration_s: 3600
