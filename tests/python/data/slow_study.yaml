# A study long enough to interrupt (tests/python/test_batch.py, Ctrl-C): the full Bullet paper
# path with both controllers over six values of a gain, 12 runs of seconds each.
name: python_slow
base: ../../../scenarios/paper_path_bullet.yaml
seed: 3
controllers: [stsmc, smc]
sweeps:
  - key: controller.ke[0]
    values: [1.0, 1.1, 1.2, 1.3, 1.4, 1.5]
