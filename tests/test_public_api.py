"""The package's public API: every exported name resolves, and importing the package is light."""

from __future__ import annotations

import subprocess
import sys

import pytest

import mmrf_cli


@pytest.mark.parametrize("name", mmrf_cli.__all__)
def test_every_public_name_resolves_to_what_its_module_defines(name: str) -> None:
    value = getattr(mmrf_cli, name)
    assert value is not None
    if name != "__version__":
        assert getattr(sys.modules[mmrf_cli._EXPORTS[name]], name) is value


def test_an_unknown_name_is_an_attribute_error_naming_it() -> None:
    with pytest.raises(AttributeError, match="no attribute 'Wrold'"):
        _ = mmrf_cli.Wrold


def test_importing_the_package_imports_no_physics_or_numpy() -> None:
    code = (
        "import sys, mmrf_cli; "
        "print([m for m in ('numpy', 'pybullet', 'ompl') if m in sys.modules])"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
