"""The validation manoeuvres the physics studies run (tools/physics_convergence.py,
tools/cross_engine.py): each a bundled scenario on the Bullet robot with the real firmware under
the paper's STSMC, with the overrides that make it test what it is named for."""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[1]
MANOEUVRES = {
    "straight_stop": ROOT / "scenarios" / "physics" / "straight_stop.yaml",
    "spin": ROOT / "scenarios" / "physics" / "spin.yaml",
    "circle": ROOT / "scenarios" / "physics" / "circle.yaml",
    "paper_path": ROOT / "scenarios" / "paper_path_bullet.yaml",
    "push": ROOT / "scenarios" / "disturbances" / "push.yaml",
    "friction_patch": ROOT / "scenarios" / "disturbances" / "friction_patch.yaml",
}
# the bundled patch (friction 0.2) never limits the traction behind the firmware's ramps (the
# disturbance table of docs/results.md: it changes nothing); at 0.02 the robot slips on it,
# which is what the studies must see
OVERRIDES = {"friction_patch": {"disturbances[0].friction": 0.02, "disturbances[0].lateral_friction": 0.02}}

