# Paper Fig. 12: the ego drives a left-hand circle (R = 35 m) at 20 km/h; a pole 2.5 m outside
# the lane centles:
  ? ego: [[0, 5.5556]]
frames: 200                  # 10 s
dt: 0.05
sensor: stereo
cZZZZamera: { width: 640, height: 480, f }
checks:
  - { metric: objects.pole.speed_mae_kmh, max: 1.0 }
  - { metric: objects.pole.static_label_fraction, min: 0.9 }   # "labelled static"
panel_frames: [60, 100]
