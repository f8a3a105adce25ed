"""The venv is the pinned environment: `make setup` (uv pip sync, or pip where uv cannot be had) installs
exactly environment.txt's versions, and pip's index settings reach uv (varp/uv_install.py)."""

import re
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

from varp.uv_install import pip_settings, uv_settings

ROOT = Path(__file__).resolve().parent.parent
# What a venv holds beside the pins: the installers themselves (pip's fallback has pip).
INSTALLERS = {"pip", "setuptools", "wheel", "uv"}


def _name(name: str) -> str:
    return re.sub(r"[-_.]+", "-", name).lower()   # PEP 503


def pins() -> dict:
    found = {}
    for line in (ROOT / "environment.txt").read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            name, sep, version = line.partition("==")
            assert sep, f"environment.txt: {line!r} is not pinned with =="
            found[_name(name)] = version.strip()
    return found


def test_the_venv_holds_exactly_the_pins():
    assert Path(sys.prefix).resolve() == (ROOT / ".venv").resolve() or (ROOT / ".venv").is_symlink(), \
        "run the tests in the project's venv (make test)"
    installed = {_name(d.metadata["Name"]): d.version for d in metadata.distributions()}
    wanted = pins()
    assert len(wanted) > 100
    wrong = {name: (version, installed.get(name)) for name, version in wanted.items() if installed.get(name) != version}
    assert wrong == {}, "pinned version, installed version"
    extra = set(installed) - set(wanted) - INSTALLERS
    assert extra == set(), "installed but not pinned"


def test_pip_settings_take_pips_precedence():
    listing = ("global.index-url='https://global/simple'\n"
               "install.index-url='https://install/simple'\n"
               "global.find-links='/opt/wheels'\n"
               ":env:.find-links='/opt/env-wheels'\n"
               "global.extra-index-url='file:///opt/a\\nfile:///opt/b'\n"
               "garbage line\n")
    settings = pip_settings(listing)
    assert settings["index-url"] == "https://install/simple"
    assert settings["find-links"] == "/opt/env-wheels"
    flags, env = uv_settings(settings)
    assert flags[:2] == ["--index-url", "https://install/simple"]
    assert ["--extra-index-url", "file:///opt/a"] == flags[flags.index("file:///opt/a") - 1:flags.index("file:///opt/a") + 1]
    assert "file:///opt/b" in flags and flags[-2:] == ["--index-strategy", "unsafe-best-match"]
    assert env == {}


def test_pip_settings_of_this_machine_reach_uv():
    """What pip is set to here (mirror, local folders, certificate) is what uv is given."""
    base = Path(sys.base_prefix) / "bin" / "python3"     # the venv has no pip; the Python it came from has
    listing = subprocess.run([str(base), "-m", "pip", "config", "list"], capture_output=True, text=True)
    if listing.returncode != 0:
        pytest.skip(f"no pip beside {base}: {listing.stderr.strip()[-200:]}")
    settings = pip_settings(listing.stdout)
    flags, env = uv_settings(settings)
    for name, flag in (("index-url", "--index-url"), ("find-links", "--find-links")):
        for value in settings.get(name, "").split():
            assert flags[flags.index(value) - 1] == flag
    if "cert" in settings:
        assert env["SSL_CERT_FILE"] == settings["cert"]
