# fanuc_lrmate200id: FANUC LR Mate 200iD (7 kg, 717 mm), standard DH.
# Sources: FANUC, "LR Mate 200iD" data sheet / mechanical unit operator's manual (B-83494EN;
# "Specifications": motion range and maximum speed per axis; the operating space figure). Link
# dimensions: J2 50 mm forward of J1 and 330 mm above the foot, upper arm 330 mm, J4 35 mm above
# J3, J3 to the wrist centre 335 mm, wrist centre to the flange 80 mm; reach 717 mm (to the
# wrist centre).
# Joint zero: upper arm upright, forearm pointing forward; directions as in ROS-Industrial's
# fanuc_lrmate200id_support (J1, J2 about +z, +y; J3, J5 about -y; J4, J6 about -x). FANUC's
# controller couples J2 and J3 (its J3 is measured from the horizontal, so it is this model's
# q3 + q2): the controller's convention is therefore not recorded, and no export format here is
# FANUC's own. Motion ranges: J1 340 deg, J2 245 deg (-100..+145), J3 420 deg, J4 380 deg, J5
# 250 deg, J6 720 deg; how the J3 range splits about its zero, and that it is given in the
# coupled convention, are uncertain here: modelled as +-210 deg of the relative q3.
# Accelerations and jerks are not published: pickplace's rule (docs/robot-file.md), 4/s x
# max_velocity and 10/s x max_acceleration. Spherical wrist: the OPW closed form.
name: fanuc_lrmate200id
description: FANUC LR Mate 200iD (data sheet dimensions and axis data)
units: {length: mm, angle: deg}
convention: standard
joints:
  - {name: J1, d:  330, a:  50, alpha: -90, offset:   0, min: -170, max: 170, max_velocity:  450, max_acceleration: 1800, max_jerk: 18000}
  - {name: J2, d:    0, a: 330, alpha: 180, offset: -90, min: -100, max: 145, max_velocity:  380, max_acceleration: 1520, max_jerk: 15200}
  - {name: J3, d:    0, a:  35, alpha: -90, offset:   0, min: -210, max: 210, max_velocity:  520, max_acceleration: 2080, max_jerk: 20800}
  - {name: J4, d: -335, a:   0, alpha:  90, offset:   0, min: -190, max: 190, max_velocity:  550, max_acceleration: 2200, max_jerk: 22000}
  - {name: J5, d:    0, a:   0, alpha: -90, offset:   0, min: -125, max: 125, max_velocity:  545, max_acceleration: 2180, max_jerk: 21800}
  - {name: J6, d:  -80, a:   0, alpha: 180, offset: 180, min: -360, max: 360, max_velocity: 1000, max_acceleration: 4000, max_jerk: 40000}
poses:
  home: [0, 0, 0, 0, 0, 0]
# Controller conventions (docs/export.md): none recorded (FANUC's J2/J3 coupling, above; no
# export format of this tool is FANUC's). Exported programs use the model's angles and say so.
