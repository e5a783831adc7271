"""The regular (non-editable) wheel: it installs only ``forceasm``, carries its data, and runs the README quickstart.

The wheel is built from this checkout and installed into a fresh virtual environment
that sees the test environment's dependencies (numpy, Drake, …) through a plain path
entry — so neither this checkout nor its editable install is importable there — and the
README's quickstart runs as doctests from a directory outside the checkout.
"""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from forceasm import ROOT


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out),
                    str(ROOT)], check=True, capture_output=True, text=True)
    (path,) = out.glob("forceasm-*.whl")
    return path


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """A fresh venv with the wheel installed; returns its python."""
    env_dir = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env_dir)], check=True)
    python = env_dir / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    (site / "test_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-index", "-q", "--target", str(site),
                    str(wheel)], check=True, capture_output=True, text=True)
    return python


def test_the_wheel_installs_only_the_forceasm_package_with_its_data(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    top = {name.split("/")[0] for name in names if not name.split("/")[0].endswith(".dist-info")}
    assert top == {"forceasm"}
    assert "forceasm/_data/pham1979/insertion.toml" in names
    assert "forceasm/sims/insertion.py" in names


def test_the_readme_quickstart_runs_from_the_installed_wheel_outside_the_checkout(installed, tmp_path):
    (tmp_path / "README.md").write_text((ROOT / "README.md").read_text(encoding="utf-8"), encoding="utf-8")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    where = subprocess.run([str(installed), "-c", "import forceasm, forceasm.data as d; print(forceasm.__file__); "
                            "print(d.DATA)"], cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    package, data = where.stdout.split()
    assert Path(package).is_relative_to(installed.parent.parent) and not Path(package).is_relative_to(ROOT)
    assert Path(data).is_relative_to(Path(package).parent)
    run = subprocess.run([str(installed), "-m", "pytest", "-q", "-p", "no:cacheprovider", "--rootdir", str(tmp_path),
                          "--doctest-glob=README.md", "README.md"], cwd=tmp_path, env=env, capture_output=True,
                         text=True)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-2000:]
