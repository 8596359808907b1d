# forcelink-master: a simulated operator doing seed 001's reach task with a Cartesian handle (the Falcon's
# workspace and force) coupled to the 3-DOF arm's tip; the operator sees only the slave's feedback and goes
# over what blocks it. Run against:
#   forcelink-slave --config configs/slave-manipulator3-cartesian.yaml
# With a real Falcon instead: configs/master-falcon-manipulator3.yaml.
rate_hz: 1000
task_file: tasks/reach-obstacles.yaml
mapping:
  kind: coupling
  coupling_stiffness: 300          # K [N/m]: the slave's (it closes the coupling and checks)
  coupling_damping: 10             # B [N*s/m]
  engage_below: 1.0                # [N]
  workspace:                       # the handle's +-4 cm cube covers the targets and the detours over them
    origin_m: [0.20, 0.09, 0.16]   # the slave point of the handle's centre [m]
    scale: 6                       # slave metres per handle metre
    axes: "-z,-x,y"                # the Falcon's frame: pushing the handle away reaches forward, up is up
device:
  kind: reach_operator
  max_force_n: 9.0                 # the Falcon's
  workspace_half_m: 0.04
  handle_mass_kg: 0.3
  vision_delay_s: 0.1
  hand:
    stiffness_npm: 300
    damping_nspm: 30
    max_force_n: 8
    reach: {speed_mps: 0.15, stall_s: 0.6, clearance_m: 0.06, tries: 3}
