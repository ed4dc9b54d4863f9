"""The scenario: one dataclass tree for every AUVMS (tree.py), loaded, extended and
overridden from YAML (io.py), checked (checks.py), files of the earlier release handled
(legacy.py). docs/scenarios.md is the user's guide."""

from auvms_drake.errors import ScenarioError
from auvms_drake.scenario.checks import uncertain_names, validate
from auvms_drake.scenario.io import (
    apply_overrides,
    broadcast_value,
    builtin_names,
    dump_scenario,
    load_scenario,
    read_text_file,
    scenario_from_yaml,
)
from auvms_drake.scenario.tree import Scenario

__all__ = [
    "Scenario", "ScenarioError", "load_scenario", "apply_overrides", "dump_scenario", "scenario_from_yaml",
    "builtin_names", "broadcast_value", "read_text_file", "validate", "uncertain_names",
]
