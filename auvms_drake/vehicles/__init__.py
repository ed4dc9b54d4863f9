"""The shipped vehicles: their models and the numbers each cites.

The models are the top-level models/ folder of the source tree (URDFs and package.xml, the
package `auvms_drake`), installed as auvms_drake/models by the wheel, so that
`package://auvms_drake/...` resolves from either (`models_dir`). Their scenarios, which hold
every number a run uses, are auvms_drake/scenarios/*.yaml. `bluerov2_heavy`: the BlueROV2
Heavy with a 4-DOF Reach-Alpha-like arm (docs/vehicles/bluerov2_heavy_reach_alpha.md);
`paper_auvms`: the planar AUVMS of Londhe et al. (2017), and its Table 2.
"""

from __future__ import annotations

import pathlib

_PACKAGE = pathlib.Path(__file__).resolve().parents[1]


def models_dir() -> pathlib.Path:
    """The folder of the shipped models and their package.xml: auvms_drake/models in an
    installed wheel, the source tree's models/ otherwise (an editable install)."""
    installed = _PACKAGE / "models"
    if (installed / "package.xml").is_file():
        return installed
    return _PACKAGE.parent / "models"


def package_xml() -> pathlib.Path:
    """models_dir()/package.xml, or FileNotFoundError saying where it was looked for."""
    path = models_dir() / "package.xml"
    if not path.is_file():
        raise FileNotFoundError(f"the shipped models' package.xml is missing (looked in {_PACKAGE / 'models'} and {path.parent})")
    return path


__all__ = ["models_dir", "package_xml"]
