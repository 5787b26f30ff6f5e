# The sensor-mount mission end to end (issue 6): the orchestrator sends the
# sprayer to spray resin on the pier wall and the manipulator to find the blob,
# approach it on a planned, model-corrected trajectory, press the sensor on it
# at 5 N for the 300 s cure, let go and fly home. Orchestrator and agents talk
# over Cyclone DDS on a private loopback domain. Units: SI; *_deg: degrees.
scenario:
  name: bridge_mission
  seed: 11
  max_duration_s: 900

world:
  step_s: 0.001
  # The reference bridge: the pier wall's face is the plane x = 6 m.
  wind:
    steady: [0.5, 0.0, 0.0]
    gust_standard_deviation: 0.2
    gust_time_constant: 2.0
  bond:                     # the resin: what the sensor's bond needs
    required_overlap: 0.5
    worklife_s: 600
    cure_s: 300
    force_min_n: 1.0
    force_max_n: 25.0
    max_interruption_s: 10

vehicles:
  manipulator:
    type: manipulator
    start: {position: [0.0, -2.0, 0.0], yaw_deg: 0}
  sprayer:
    type: sprayer
    start: {position: [0.0, 2.0, 0.0], yaw_deg: 0}

# Named places a mission request may give instead of coordinates
# (`bondline serve`: "site": "pier-wall"). Each point lies on a bridge
# element's face; its normal points out of it.
sites:
  - name: pier-wall
    point: [6.0, 0.0, 3.0]
    normal: [-1.0, 0.0, 0.0]
    description: the pier wall's face, 3 m up, mid-width (the target of the mission below)
  - name: pier-wall-north
    point: [6.0, 1.0, 3.0]
    normal: [-1.0, 0.0, 0.0]
    description: the pier wall's face, 3 m up, 1 m north of pier-wall

missions:
  pier_wall:
    target: [6.0, 0.0, 3.0]   # on the pier wall's face
    normal: [-1.0, 0.0, 0.0]  # delta = 0: approached horizontally
    force_n: 5.0
    cure_s: 300
    worklife_s: 600
    sensor: accelerometer
    spray_duration_s: 4
    sprayer: sprayer
    manipulator: manipulator
