"""STSMC against conventional SMC on the paper's path: errors and commands over time, and the
metrics side by side (docs/python.md). Usage, from the source tree after a build:

    PYTHONPATH=build/python /usr/bin/python3 python/examples/stsmc_vs_smc.py [OUT.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import twistbench

root = pathlib.Path(__file__).resolve().parents[2]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "stsmc_vs_smc.png")

runs = {law: twistbench.run(root / "scenarios" / "paper_path.yaml", {"controller.type": law})
        for law in ("stsmc", "smc")}

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 7))
for law, r in runs.items():
    log = r.log
    axes[0].plot(log["t_s"], log["Lh_e_m"], label=law)
    axes[1].plot(log["t_s"], log["phi_e_rad"], label=law)
    axes[2].plot(log["t_s"], log["w_cmd_radps"], label=law, linewidth=0.8)
axes[0].set_ylabel("Lh_e [m]")
axes[1].set_ylabel("phi_e [rad]")
axes[2].set_ylabel("w_cmd [rad/s]")
axes[2].set_xlabel("t [s]")
axes[0].legend()
fig.suptitle("paper_path, kinematic robot: STSMC vs SMC")
fig.tight_layout()
fig.savefig(out, dpi=100)

names = ["rms_Lh_e_m", "max_Lh_e_m", "rms_phi_e_rad", "tv_v_cmd_mps_per_s",
         "tv_w_cmd_radps_per_s"]
print(f"{'metric':24}" + "".join(f"{law:>10}" for law in runs))
for name in names:
    print(f"{name:24}" + "".join(f"{r.metrics[name]:10.4f}" for r in runs.values()))
print(f"status: " + ", ".join(f"{law} {r.status}" for law, r in runs.items()) + f"; plot: {out}")
