# STSMC against SMC and boundary-layer SMC carrying a payload on the Bullet robot, from 2 kg to
# 20 kg (the Pioneer carries up to 23 kg), 0.3 m above the floor and 0.1 m behind the axle.
name: payload
base: bases/payload.yaml
seed: 21
controllers: [stsmc, smc, smc_bl]
sweeps:
  - {key: "disturbances[0].mass_kg", values: [2, 5, 10, 20]}
