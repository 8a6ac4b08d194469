# Identification of the velocity response with a multisine (docs/identify.md): open loop, v
# about 0.2 m/s and w about 0 rad/s, eight sines from 0.05 to 1.5 Hz each (all multiples of
# 0.05 Hz: a 20 s window holds whole periods of every one), Schroeder's phases. The bounds keep
# the signal inside the firmware's ramps as well as its caps: |dv/dt| <= 0.08 / 8 x 2 pi x 4.45
# Hz = 0.28 m/s^2 (TransAccel 0.3), |dw/dt| <= 0.4 / 8 x 2 pi x 4.45 = 1.40 rad/s^2 (RotAccel
# 1.745), so what is identified is the robot's response, not the ramps'. The per-frequency gain
# and phase are a Bode plot of each channel (tools/validation.py).
#   twistbench run scenarios/identify/multisine.yaml && twistbench identify runs/identify_multisine
name: identify_multisine
duration_s: 122
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
reference:
  type: multisine
  v_mean_mps: 0.2
  v_amplitude_mps: 0.08
  w_mean_radps: 0
  w_amplitude_radps: 0.4
  frequencies_hz: [0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5]
  start_s: 2
controller:
  type: fl
  period_s: 0.1
  feedback: none
output:
  dir: ../../runs/identify_multisine
