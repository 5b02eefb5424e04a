# staubli_tx2_60: Staubli TX2-60 (670 mm), standard DH.
# Sources: Staubli, "TX2-60 / TX2-60L" data sheet and the TX2-60 instruction manual
# ("Dimensions", "Amplitude, speed and resolution" per axis). Link dimensions (the TX60 / TX2-60
# arm): axis 2 375 mm above the foot, a 20 mm shoulder offset along axis 2, upper arm 290 mm,
# forearm (axis 3 to the wrist centre) 310 mm, wrist centre to the flange 70 mm; reach 670 mm
# (to the flange). Zero: the arm upright ("candle"), every axis as Staubli turns it.
# Amplitudes J1 +-180, J2 +-127.5, J3 +-142.5, J4 +-270, J5 -121..+132.5, J6 +-270 deg; nominal
# speeds J1 435, J2 410, J3 540, J4 995, J5 1065, J6 1445 deg/s: these speed figures are from
# memory of the TX2-60 data sheet and uncertain (the older TX60's are lower). Accelerations and
# jerks are not published: pickplace's rule (docs/robot-file.md), 4/s x max_velocity and 10/s x
# max_acceleration. Spherical wrist with a shoulder offset: the OPW closed form.
name: staubli_tx2_60
description: Staubli TX2-60 (data sheet dimensions and axis data; speeds uncertain)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: J1, d: 375, a:   0, alpha: -90, offset:   0, min: -180,   max: 180,   max_velocity:  435, max_acceleration: 1740, max_jerk: 17400}
  - {name: J2, d:  20, a: 290, alpha:   0, offset: -90, min: -127.5, max: 127.5, max_velocity:  410, max_acceleration: 1640, max_jerk: 16400}
  - {name: J3, d:   0, a:   0, alpha:  90, offset:  90, min: -142.5, max: 142.5, max_velocity:  540, max_acceleration: 2160, max_jerk: 21600}
  - {name: J4, d: 310, a:   0, alpha: -90, offset:   0, min: -270,   max: 270,   max_velocity:  995, max_acceleration: 3980, max_jerk: 39800}
  - {name: J5, d:   0, a:   0, alpha:  90, offset:   0, min: -121,   max: 132.5, max_velocity: 1065, max_acceleration: 4260, max_jerk: 42600}
  - {name: J6, d:  70, a:   0, alpha:   0, offset:   0, min: -270,   max: 270,   max_velocity: 1445, max_acceleration: 5780, max_jerk: 57800}
poses:
  home: [0, 0, 0, 0, 0, 0]
  ready: [0, 45, 90, 0, 45, 0]
# Controller conventions (docs/export.md): none recorded: Staubli's controller runs VAL 3, not one
# of the export formats here. Exported programs use the model's angles and say so.
