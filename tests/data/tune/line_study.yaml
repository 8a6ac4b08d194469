# The one run every candidate of tests/data/tune/initial_pose.yaml makes.
name: line_ideal
base: line_ideal.yaml
seed: 3
