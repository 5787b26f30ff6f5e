# The sprayer sprays a blob of resin at a target on the pier wall of the
# reference bridge (face x = 6 m, facing -x) and leaves; the manipulator then
# flies a survey pass in front of it at 1.3-1.7 m camera range while moving,
# its camera streaming and its agent running the blob perception (paper
# section 6, Figures 7-8). The report's `detection` compares the filtered
# world estimate with the centroid of the paint that really landed.
# Units: SI; angles in keys ending in _deg are degrees. Every key and its
# default: `bondline config schema`.
scenario:
  name: spray_detect
  seed: 5
  max_duration_s: 120

world:
  step_s: 0.001
  # No `bridge:` list: the reference bridge.

vehicles:
  sprayer:
    type: sprayer
    start: {position: [2.0, 2.0, 0.0], yaw_deg: 0}
    route:
      takeoff_altitude: 3.0
      cruise_speed: 1.5
      waypoints:
        - {position: [4.75, 0.0, 3.0], yaw_deg: 0, hold_s: 2.5}                  # nozzle 1 m from the wall: settle
        - {position: [4.75, 0.0, 3.0], yaw_deg: 0, hold_s: 2.0, spray_on: true}  # spray 2 s hovering still
        - {position: [3.5, 0.0, 3.0], yaw_deg: 0, speed: 0.5}             # back off
        - {position: [2.0, 2.5, 2.0], yaw_deg: 0}

  manipulator:
    type: manipulator
    start: {position: [0.0, -2.0, 0.0], yaw_deg: 0, delay_s: 12}
    route:
      takeoff_altitude: 3.0
      cruise_speed: 1.5
      waypoints:
        - {position: [4.5, -0.45, 3.0], yaw_deg: 0, hold_s: 1.0}                        # survey start
        - {position: [4.2, 0.45, 3.05], yaw_deg: 0, speed: 0.25, camera_on: true}        # the pass, moving
        - {position: [1.0, -2.0, 2.5], yaw_deg: 0}
    perception: {}   # the defaults (Figure 6 pipeline, lock after 10 frames within 6 mm)
