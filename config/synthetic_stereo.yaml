# Synthetic stereo source (sim/synthetic_stereo): renders the ball through the
# rig of config/cameras.yaml. The defaults model the paper's cameras
# (125 fps, 640 x 480) with a short exposure and a clean industrial sensor.
render:
  fps: 125
  # Shutter time: at 10 m/s the ball smears 20 mm (half its diameter).
  exposure_ms: 2.0
  # Gaussian sensor noise, standard deviation in 8-bit levels per channel
  # (a good machine-vision sensor at moderate gain: 1.5 to 3).
  noise_sigma: 2.0
  ball_colour: orange   # orange | white
  ball_radius_m: 0.02
  # Share of the light on the ball that is diffuse; the rest comes from one
  # lamp above (Lambert shading). Competition halls light the table evenly
  # from many luminaires (ITTF: >= 1000 lux, uniform), so 0.5; 0.3 is one
  # harsh lamp, whose dark lower rim biases detected centres upward.
  ambient_light: 0.5
  # Anti-aliasing: spatial_samples^2 rays per pixel, each at time_samples
  # instants of the exposure (16 x 4 = 64 samples: smooth edges and blur).
  spatial_samples: 4
  time_samples: 4
  # Orange poster and disc on the back wall, orange mat on the floor.
  static_distractors: true
  # The opponent's hand: a skin-coloured 11 cm blob moving at the far end.
  skin_blob: true
  # Pre-noised copies of the static scene cycled per frame (speed).
  noise_variants: 8
  seed: 1
  # Per camera and frame: the frame is lost (exercises pairing).
  drop_probability: 0.0
  # Uniform +- jitter on each camera's timestamp.
  timestamp_jitter_ms: 0.0
