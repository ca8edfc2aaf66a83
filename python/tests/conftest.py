"""Shared fixtures: the repository's examples and the `camforge` command line to compare with.

The command line is `$CAMFORGE_BIN`, else `target/release/camforge`, else
`target/debug/camforge` (under `$CARGO_TARGET_DIR` when it is set, else the repository's
`target/`).
"""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def find_cli() -> Path:
    env = os.environ.get("CAMFORGE_BIN")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR") or ROOT / "target")
    for profile in ("release", "debug"):
        candidate = target / profile / "camforge"
        if candidate.is_file():
            return candidate
    pytest.exit(
        "no camforge binary: build it (cargo build) or set CAMFORGE_BIN", returncode=4
    )


class Cli:
    """Runs the command line and reads what it prints."""

    def __init__(self, path: Path):
        self.path = path

    def run(self, *args, cwd=ROOT):
        return subprocess.run(
            [str(self.path), *map(str, args)],
            cwd=cwd,
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
            check=False,
        )

    def json(self, *args, expect_rc=0):
        """`json.loads` of the command's standard output; asserts its exit code."""
        done = self.run(*args, "--json")
        assert done.returncode == expect_rc, done.stderr
        return json.loads(done.stdout)

    def error(self, *args, expect_rc=2):
        """The command's error message (standard error without `error: `)."""
        done = self.run(*args)
        assert done.returncode == expect_rc, (done.stdout, done.stderr)
        text = done.stderr.strip()
        assert text.startswith("error: "), text
        return text[len("error: ") :]


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(find_cli())
