# The sensor-mount mission on the underside of the girder, a face inclined so
# that its outward normal points 68 degrees below the horizontal (approach
# angle delta = 68 degrees). The sprayer's nozzle and the manipulator's camera
# are mounted tilted up for overhead work. Units: SI; *_deg: degrees.
scenario:
  name: bridge_mission_incline
  seed: 23
  max_duration_s: 900

world:
  bridge:
    - {name: deck, center: [0.0, 0.0, 8.4], size: [20.0, 8.0, 0.8]}
    # Pitched 22 degrees: the lower face's normal is (-sin 22, 0, -cos 22),
    # 68 degrees below the horizontal; its centre is at (0.8876, 2.5, 7.3218).
    - {name: girder, center: [1.0, 2.5, 7.6], size: [3.0, 0.8, 0.6], rpy_deg: [0, 22, 0],
       stiffness: 2.0e5, damping: 2.0e3, friction: 0.6}
  bond:
    required_overlap: 0.5
    worklife_s: 600
    cure_s: 300
    force_min_n: 1.0
    force_max_n: 25.0
    max_interruption_s: 10

vehicles:
  manipulator:
    type: manipulator
    start: {position: [-3.0, 2.5, 0.0], yaw_deg: 0}
    camera:
      rpy: [0.0, -1.1868, 0.0]   # looking 68 degrees up (REP-103: negative pitch is nose up)
  sprayer:
    type: sprayer
    start: {position: [-3.0, -1.0, 0.0], yaw_deg: 0}
    sprayer:
      nozzle_direction: [0.374607, 0.0, 0.927184]   # along the face's inward normal when facing it

# Named places a mission request may give instead of coordinates
# (`bondline serve --scenario bridge_mission_incline`: "site": "girder-68").
sites:
  - name: girder-68
    point: [0.8876, 2.5, 7.3218]
    normal: [-0.374607, 0.0, -0.927184]
    description: the centre of the girder's lower face, its normal 68 degrees below the horizontal (the target of the mission below)

missions:
  girder_underside:
    target: [0.8876, 2.5, 7.3218]
    normal: [-0.374607, 0.0, -0.927184]
    force_n: 5.0
    cure_s: 300
    worklife_s: 600
    sensor: tilt_meter
    spray_duration_s: 4
    sprayer: sprayer
    manipulator: manipulator
