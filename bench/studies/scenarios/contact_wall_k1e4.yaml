# bench/studies: contact_wall with the pier wall at 1e4 N/m (the stiffness sweep's walls, one file each
# so that scenario_seeds.py can run them over seeds).
# The manipulator presses the sensor against the vertical pier wall (approach
# angle delta = 0) with 5 N and holds it, then retracts and lands (paper
# section 7, Figure 10). The controller does not know the wall's stiffness.
scenario:
  name: contact_wall_k1e4
  seed: 21
  max_duration_s: 400

world:
  bridge:
    - {name: pier_wall, center: [7.0, 0.0, 4.0], size: [2.0, 4.0, 8.0], stiffness: 1e4, damping: 1.0e3, friction: 0.8}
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
      hold_s: 120
