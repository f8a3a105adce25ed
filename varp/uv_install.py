"""`make setup`'s installer: run uv with the package index settings pip has on this machine.

uv reads its index from its own settings (`UV_*`, `uv.toml`), not from pip's (`pip.conf`, `PIP_*`). A
machine whose packages come from a mirror, a local folder or extra indexes tells pip so, and uv alone
would go to PyPI instead, or fail where PyPI cannot be reached. This script asks pip what it is set to
(`python -m pip config list`, run by the bootstrap venv's Python, which has pip) and hands the same
settings to uv, then runs it:

    build/bootstrap/bin/python -I varp/uv_install.py build/bootstrap/bin/uv pip sync ... environment.txt

It imports nothing but the standard library (it runs before .venv exists; `-I` keeps varp/ off
sys.path), so it is a script as much as a module; the tests import `uv_settings`.

Where pip is told of several indexes it takes the best version across all of them; uv by default takes
a package from the first index that has it. `--index-strategy unsafe-best-match` is pip's rule.
"""

from __future__ import annotations

import ast
import os
import shlex
import subprocess
import sys

# pip's option -> uv pip's option; options that take several values (space-separated in pip's
# settings) give one uv option each.
FLAGS = {"index-url": "--index-url", "extra-index-url": "--extra-index-url", "find-links": "--find-links",
         "trusted-host": "--allow-insecure-host", "constraint": "--constraint"}
# pip's option -> the environment variable uv reads for it.
ENV = {"cert": "SSL_CERT_FILE", "client-cert": "SSL_CLIENT_CERT", "timeout": "UV_HTTP_TIMEOUT",
       "default-timeout": "UV_HTTP_TIMEOUT", "proxy": "HTTPS_PROXY"}
# pip's precedence: an environment variable over a config file's [install] over its [global].
RANK = {"global": 0, "install": 1, ":env:": 2}


def pip_settings(listing: str) -> dict:
    """The options of `pip config list`'s output, each at the precedence pip gives it.

    >>> pip_settings("global.index-url='https://mirror/simple'\\n:env:.index-url='https://env/simple'\\n")
    {'index-url': 'https://env/simple'}
    """
    found = {}
    for line in listing.splitlines():
        key, sep, value = line.partition("=")
        section, dot, name = key.strip().rpartition(".")
        if not (sep and dot) or section not in RANK:
            continue
        try:
            value = ast.literal_eval(value.strip())
        except (ValueError, SyntaxError):
            value = value.strip().strip("'\"")
        if name not in found or RANK[section] >= found[name][0]:
            found[name] = (RANK[section], str(value))
    return {name: value for name, (_, value) in found.items()}


def uv_settings(settings: dict) -> tuple[list, dict]:
    """uv's options and environment for pip's settings (from `pip_settings`).

    >>> uv_settings({"extra-index-url": "file:///opt/a file:///opt/b", "cert": "/etc/ca.crt"})
    (['--extra-index-url', 'file:///opt/a', '--extra-index-url', 'file:///opt/b', '--index-strategy', 'unsafe-best-match'], {'SSL_CERT_FILE': '/etc/ca.crt'})
    >>> uv_settings({})
    ([], {})
    """
    flags, env = [], {}
    for name, value in settings.items():
        if name in FLAGS:
            for item in value.split():
                flags += [FLAGS[name], item]
        elif name in ENV:
            env[ENV[name]] = value
        elif name == "no-index" and value.lower() in ("1", "true", "yes", "on"):
            flags.append("--no-index")
    if "extra-index-url" in settings or "find-links" in settings:
        flags += ["--index-strategy", "unsafe-best-match"]
    return flags, env


def main(argv: list) -> int:
    """Run `argv` (uv and its subcommand, e.g. `uv pip sync ... environment.txt`) with pip's index
    settings added after the subcommand's words.

    >>> main(["uv"])            # too few words: the usage, on stderr, and exit status 2
    2
    """
    if len(argv) < 3:
        print("usage: python -I varp/uv_install.py UV pip sync|install [uv options] REQUIREMENTS", file=sys.stderr)
        return 2
    listing = subprocess.run([sys.executable, "-m", "pip", "config", "list"], capture_output=True,
                             text=True).stdout
    flags, env = uv_settings(pip_settings(listing))
    command = argv[:3] + flags + argv[3:]
    if flags or env:
        shown = [f"{k}={v}" for k, v in env.items()] + flags
        print(f"    (pip's index settings, given to uv: {shlex.join(shown)})", file=sys.stderr)
    return subprocess.run(command, env={**os.environ, **env}).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
