"""The package installs like any other: a wheel (built here, installed into a temporary
target) runs the planar and the 3-D scenarios from a folder outside the source tree, and
every subpackage is listed for the wheel."""

import os
import pathlib
import subprocess
import sys
import tomllib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_every_subpackage_is_listed_for_the_wheel():
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "auvms_drake").rglob("__init__.py")}
    found |= {"auvms_drake.models", "auvms_drake.scenarios"}  # data packages: the models (mapped) and the scenarios
    assert found == listed


@pytest.fixture(scope="module")
def installed_wheel(tmp_path_factory):
    """A wheel of the source tree installed (without dependencies) into a temporary target."""
    tmp = tmp_path_factory.mktemp("wheel")
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp / "dist"), str(ROOT)],
                           capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stderr[-2000:]
    (wheel,) = (tmp / "dist").glob("auvms_drake-*.whl")
    target = tmp / "site"
    install = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                             capture_output=True, text=True, timeout=600)
    assert install.returncode == 0, install.stderr[-2000:]
    return target


def _run_installed(target, cwd, *args):
    env = {**os.environ, "PYTHONPATH": str(target)}
    code = ("import sys, auvms_drake, auvms_drake.cli as cli; print('FROM', auvms_drake.__file__); "
            "sys.exit(cli.main(sys.argv[1:]))")
    return subprocess.run([sys.executable, "-c", code, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("scenario, controller", [("paper", "proposed"), ("bluerov2_heavy_alpha", "none")])
def test_the_installed_wheel_runs_both_scenario_families_outside_the_source_tree(installed_wheel, tmp_path, scenario, controller):
    out = tmp_path / "out"
    result = _run_installed(installed_wheel, tmp_path, "run", "--scenario", scenario, "--controller", controller,
                            "--duration", "0.5", "--no-recording", "--out", str(out))
    assert result.returncode == 0, result.stderr[-2000:]
    origin = next(line for line in result.stdout.splitlines() if line.startswith("FROM "))
    assert str(installed_wheel) in origin  # the wheel's package, not the source tree's
    assert (installed_wheel / "auvms_drake" / "models" / "package.xml").is_file()
    assert (out / "timeseries.npz").is_file() and (out / "metrics.json").is_file()
