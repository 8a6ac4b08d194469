# STSMC against SMC and boundary-layer SMC under a sideways push of 0.2 s at 20 s, from what the
# tyres hold (40 N) to what throws the robot off the path (400 N).
name: push
base: bases/push.yaml
seed: 41
controllers: [stsmc, smc, smc_bl]
sweeps:
  - {key: "disturbances[0].force_n[1]", values: [40, 100, 200, 400]}
