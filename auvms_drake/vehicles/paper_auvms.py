"""The planar AUVMS of Londhe et al., Ocean Engineering 139 (2017): what the paper publishes
beside the model (docs/paper.md).

The rigid bodies are models/auvms_planar.urdf (Appendix A's masses, inertias and lengths);
the water, thrusters, joints, disturbance, sensors and controller are the scenario
auvms_drake/scenarios/paper.yaml, each value cited or, where the paper is silent, marked
OPEN there with the reason for the choice.
"""

MODEL_URL = "package://auvms_drake/auvms_planar.urdf"

# Table 2 of the paper: task-space error (m) of the three laws in the uncertain condition,
# keyed like `--controller`.
TABLE2 = {
    "l-pid": {"x": {"max_error": 0.0117, "rms": 0.0037, "l2": 0.0520}, "y": {"max_error": 0.0065, "rms": 0.0021, "l2": 0.0295}},
    "nl-pid": {"x": {"max_error": 0.0041, "rms": 0.0010, "l2": 0.0149}, "y": {"max_error": 0.0027, "rms": 5.9587e-4, "l2": 0.0084}},
    "proposed": {"x": {"max_error": 0.0038, "rms": 5.3609e-4, "l2": 0.0076}, "y": {"max_error": 0.0024, "rms": 3.6017e-4, "l2": 0.0051}},
}

__all__ = ["MODEL_URL", "TABLE2"]
