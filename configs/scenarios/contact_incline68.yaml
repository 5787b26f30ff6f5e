# The manipulator presses the sensor against the underside of the girder, a
# face inclined so that its outward normal points 68 degrees below the horizontal
# (approach angle delta = 68 degrees; paper Figures 11-12). 5 N along the normal.
scenario:
  name: contact_incline68
  seed: 22
  max_duration_s: 400

world:
  bridge:
    - {name: deck, center: [0.0, 0.0, 8.4], size: [20.0, 8.0, 0.8]}
    # Pitched 22 degrees: the lower face's normal is (-sin 22, 0, -cos 22),
    # 68 degrees below the horizontal; its centre is at (0.8876, 2.5, 7.3218).
    - {name: girder, center: [1.0, 2.5, 7.6], size: [3.0, 0.8, 0.6], rpy_deg: [0, 22, 0],
       stiffness: 2.0e5, damping: 2.0e3, friction: 0.6}

vehicles:
  manipulator:
    type: manipulator
    start: {position: [-3.0, 2.5, 0.0], yaw_deg: 0}
    route: {takeoff_altitude: 2.0, cruise_speed: 1.0}
    contact:
      target: [0.8876, 2.5, 7.3218]
      normal: [-0.374607, 0.0, -0.927184]
      force_n: 5.0
      hold_s: 120
