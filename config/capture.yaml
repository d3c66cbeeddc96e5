# Stereo capture: how single camera frames are paired, and the live cameras.
# See docs/vision.md for wiring the external trigger.
pairing:
  # timestamp: pair frames whose capture times differ by at most tolerance_ms
  #            (robust to a camera dropping a frame; the default).
  # frame_id:  pair by trigger counter (only if no camera ever drops a frame).
  mode: timestamp
  # Hardware-triggered cameras agree within microseconds; 1 ms absorbs USB
  # timestamp jitter and stays far below half the 8 ms frame period.
  tolerance_ms: 1.0
  # Frames kept waiting per camera for their partner before being dropped.
  max_pending: 4
live:
  left_device: /dev/video0
  right_device: /dev/video1
  width: 640
  height: 480
  fps: 125
  # Pixel format asked of the driver: YUYV (uncompressed, no decode latency)
  # or MJPG; empty keeps the driver default.
  fourcc: YUYV
  # Manual exposure in the driver's units (100 us for UVC: 20 = 2 ms, which
  # keeps motion blur of a 10 m/s ball to 20 mm); <= 0 keeps the camera's.
  exposure: 20
  # Delay from mid-exposure to the V4L2 buffer timestamp (end of readout on
  # most sensors): half the exposure plus the readout time.
  timestamp_delay_ms: 1.0
