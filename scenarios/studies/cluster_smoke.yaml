# A small, fast study for the cluster tests (tools/slurm/test_slurm.sh, docs/cluster.md): the
# kinematic paper path cut to 20 s, STSMC and SMC, three values of the first error gain: 6 runs
# of a fraction of a second each. Its point is sharding and merging, not the numbers.
name: cluster_smoke
base: ../paper_path.yaml
seed: 5
controllers: [stsmc, smc]
overrides: ["duration_s=20"]
sweeps:
  - key: controller.ke[0]
    values: [1.0, 1.25, 1.5]
