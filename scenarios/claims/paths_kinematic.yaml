# The claims over paths the paper never tried: 12 paths drawn from three families with sharp
# turns (reference.path_family: turns, lane changes, figure-eights; 4 paths each), the paper's
# gains and formation, the unicycle behind the real firmware (scenarios/path_family.yaml).
# tools/paper_claims.py compares the laws paired by path, stratified by family.
name: claims_paths_kinematic
base: ../path_family.yaml
seed: 105
controllers: [stsmc, smc, smc_bl, fl]
sweeps:
  - key: reference.path_family.family
    values: [turns, lane_change, figure_eight]
  - key: reference.path_family.path_seed
    values: [1, 2, 3, 4]
overrides: ["reference.path_family.legs=6"]
