# Both drones take off, fly their own routes around the reference bridge in one
# shared world without touching it, and land. Units: SI; angles in keys ending
# in _deg are degrees. Every key and its default: `bondline config schema`.
scenario:
  name: fly
  seed: 7
  max_duration_s: 240
  telemetry_rate_hz: 50

world:
  step_s: 0.001
  # No `bridge:` list: the reference bridge (pier wall at x = 6 m, deck
  # underside at z = 8 m, girder face inclined at 68 degrees).
  wind:
    steady: [1.0, 0.5, 0.0]
    gust_standard_deviation: 0.4
    gust_time_constant: 2.0

vehicles:
  manipulator:
    type: manipulator
    start: {position: [0.0, -2.0, 0.0], yaw_deg: 0}
    route:
      takeoff_altitude: 2.0
      cruise_speed: 1.5
      waypoints:
        - {position: [3.0, -2.0, 3.0], yaw_deg: 0}
        - {position: [4.5, -1.0, 4.0], yaw_deg: 0, hold_s: 3}   # 1.5 m in front of the pier wall
        - {position: [2.0, -3.0, 3.0], yaw_deg: 90}
        - {position: [0.0, -2.0, 2.0], yaw_deg: 0}

  sprayer:
    type: sprayer
    start: {position: [0.0, 2.0, 0.0], yaw_deg: 0, delay_s: 2}
    route:
      takeoff_altitude: 2.5
      cruise_speed: 2.0
      waypoints:
        - {position: [-2.0, 3.0, 3.0], yaw_deg: 0}
        - {position: [2.0, 3.5, 5.5], yaw_deg: 0, hold_s: 2}     # under the girder
        - {position: [4.5, 1.5, 3.5], yaw_deg: 0, hold_s: 2}     # in front of the pier wall
        - {position: [0.0, 2.0, 2.5], yaw_deg: -45}
