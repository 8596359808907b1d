# forcelink-master for soak and footprint runs: the default scripted operator, but a task that lasts an hour.
task_file: tasks/soak.yaml
device:
  kind: scripted_operator
  operator_file: operators/default.yaml
