# line_study.yaml over 300 s instead of 8: the tune the CLI test kills with SIGKILL takes a few
# seconds, so the kill lands in the middle of it.
name: line_ideal_slow
base: line_ideal.yaml
seed: 3
overrides: ["duration_s=300"]
