# The drive emulator (sim/drive_emulator, executable drive_emulator): seven
# emulated CiA 402 servo drives, each a brushless motor behind a harmonic
# drive with the drive's cascaded position/velocity/current controller.
# Node ids, gear ratios and encoder resolution come from can.yaml (the motion
# node's file), so both sides convert angles to counts the same way. Every key
# is checked: an unknown key is an error. See docs/drive_emulator.md.
drive_emulator:
  can_config: can.yaml            # relative to this file's folder
  # The drives start at rest in this file's `ready` posture (robot.joints[*],
  # matched by joint name); "" starts every joint at 0 rad.
  initial_posture_file: robot.yaml
  interface: ""                   # SocketCAN interface; "" = can.yaml's can.interface
  poll_period_ms: 1.0             # longest wait between two emulator steps (heartbeats, dynamics)
  sdo_timeout_ms: 1000            # a segmented SDO transfer stalled this long is aborted (0x05040000)
  nodes: []                       # node ids to emulate ([] = every joint of can.yaml)

  # Every drive. Our choices for a ~100 W brushless motor on a 100:1
  # harmonic drive (no datasheet of the paper's drives is available); the
  # limits let each joint reach robot.yaml's speed and acceleration limits.
  drive:
    motor_inertia_kgm2: 3.0e-5     # rotor + wave generator
    load_inertia_kgm2: 0.05        # joint side (reflected through gear_ratio^2)
    viscous_friction_nms: 0.5      # joint side, N m s/rad
    coulomb_friction_nm: 0.5       # joint side, N m
    # The flexspline as a torsion spring between gear output and link (a
    # size-20 harmonic drive is about 1-3e4 N m/rad); 0 = rigid gear. The
    # encoder is on the motor, so 0x6064 does not see the twist.
    torsional_stiffness_nm_per_rad: 1.5e4
    torsional_damping_nms_per_rad: 5.0
    torque_constant_nm_per_a: 0.05
    rated_current_a: 3.0           # continuous
    peak_current_a: 9.0            # the current controller's limit
    i2t_limit_a2s: 20.0            # integral of (i^2 - rated^2) dt before the over-current fault (EMCY 0x2310)
    max_motor_speed_rad_s: 900.0   # ~8600 rpm: 9 rad/s at the joint through 100:1
    current_loop_time_constant_s: 2.0e-4
    velocity_bandwidth_hz: 80.0    # velocity loop; gains follow from the inertia
    position_bandwidth_hz: 15.0    # position loop (P), with the CSP velocity feed-forward
    substep_s: 1.0e-4              # integration step of the dynamics
    brake_when_disabled: true      # the holding brake engages when the power stage is off
    following_error_window_rad: 0.15  # 0x6065 (joint side; 0 = off); the master stops at 0.1
    following_error_timeout_ms: 10    # 0x6066: over the window this long = fault (EMCY 0x8611)
    quick_stop_deceleration_rad_s2: 50.0  # 0x6085 (joint side), also the fault reaction ramp; within peak torque

  # Per-joint changes to `drive` (any of its keys), by node id: heavier links
  # near the shoulder.
  joint_overrides:
    - {node_id: 1, load_inertia_kgm2: 0.30}
    - {node_id: 2, load_inertia_kgm2: 0.30}
    - {node_id: 3, load_inertia_kgm2: 0.12}
    - {node_id: 4, load_inertia_kgm2: 0.08}
    - {node_id: 5, load_inertia_kgm2: 0.02, peak_current_a: 6.0}
    - {node_id: 6, load_inertia_kgm2: 0.01, peak_current_a: 6.0}
    - {node_id: 7, load_inertia_kgm2: 0.005, peak_current_a: 6.0}

  # Fault injection, times after power-on. Kinds:
  #   {kind: silent, node: 3, at_s: 2.0, duration_s: 0.5}   node neither sends nor receives (0 = for good)
  #   {kind: tpdo_delay, node: 1, at_s: 1.0, delay_us: 4000, duration_s: 0}  TPDOs leave late
  #   {kind: tpdo_drop, node: 2, at_s: 1.0, duration_s: 0.03}  TPDOs are not sent
  #   {kind: fault, node: 4, at_s: 1.5, code: 0x2310}      the drive faults (EMCY, ramp, fault)
  # The same from the command line: drive_emulator --inject kind=silent,node=3,at_s=2
  faults: []
