# The contact goals across surfaces the controller does not know: the pier-wall
# contact of contact_wall.yaml flown once per wall stiffness, 1e2 to 1e5 N/m,
# with the same controller. One run per value (in stiffness_<value>/ of the run
# folder) and one figure of the force responses; the report's `summary` has the
# goals' figures and the agent's stiffness measurement per run.
scenario:
  name: stiffness_sweep
  seed: 21
  max_duration_s: 400
  stiffness_sweep: [1.0e2, 1.0e3, 1.0e4, 1.0e5]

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
      hold_s: 120
