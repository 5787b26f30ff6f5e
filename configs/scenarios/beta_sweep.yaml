# The beta study of the paper's Figure 9: the same wall contact flown with the
# correction split 0, 25, 50, 75 and 100 % to the UAV. One run per value (in
# beta_<value>/ of the run folder) and one figure of the force responses.
scenario:
  name: beta_sweep
  seed: 23
  max_duration_s: 300
  beta_sweep: [0.0, 0.25, 0.5, 0.75, 1.0]

world:
  bridge:
    - {name: pier_wall, center: [7.0, 0.0, 4.0], size: [2.0, 4.0, 8.0], stiffness: 1.0e5, damping: 1.0e3, friction: 0.8}
    - {name: deck, center: [0.0, 0.0, 8.4], size: [20.0, 8.0, 0.8]}

vehicles:
  manipulator:
    type: manipulator
    start: {position: [2.0, 0.0, 0.0], yaw_deg: 0}
    route: {takeoff_altitude: 2.0, cruise_speed: 1.0}
    contact:
      target: [6.0, 0.0, 3.0]
      normal: [-1.0, 0.0, 0.0]
      force_n: 5.0
      hold_s: 20
