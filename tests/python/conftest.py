"""Shared helpers for the Python module's tests: the CLI of the same build and scene files.

ctest (python/CMakeLists.txt) sets PYTHONPATH to the build's python folder and ROADLOOP_EXE
to the build's `roadloop`, so the module and the CLI compared are the same build's.
"""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
SCENES = sorted((SOURCE_DIR / "scenes").glob("*.json")) + sorted(
    (SOURCE_DIR / "scenes").glob("*.geojson")
)


def scene_dict(loop, holes=()):
    road = {"loop": [list(p) for p in loop]}
    if holes:
        road["holes"] = [[list(p) for p in hole] for hole in holes]
    return {"format": "roadloop-scene", "version": 1, "road": road}


class Cli:
    """Runs the build's `roadloop` as a process."""

    def __init__(self, exe, tmp_path):
        self.exe = exe
        self.tmp_path = tmp_path
        self.count = 0

    def run(self, *args):
        return subprocess.run(
            [self.exe, *map(str, args)], capture_output=True, text=True, timeout=600
        )

    def json(self, *args, expect=(0, 1)):
        r = self.run(*args)
        assert r.returncode in expect, r.stderr
        return json.loads(r.stdout)

    def write(self, value, suffix=".json"):
        """Writes a dict as json.dumps writes it (NaN as NaN) and returns the path."""
        self.count += 1
        path = self.tmp_path / f"input{self.count}{suffix}"
        path.write_text(json.dumps(value, allow_nan=True))
        return path

    def error(self, *args):
        """The CLI's one error line for bad input (exit 2), without `roadloop: FILE:L:C: `."""
        r = self.run(*args)
        assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1, r.stderr
        line = lines[0]
        assert line.startswith("roadloop: "), line
        return line[len("roadloop: "):]

    def error_without_place(self, path, *args):
        """error(), the FILE:LINE:COL: part removed: what the module says for a value."""
        line = self.error(*args)
        prefix = f"{path}:"
        assert line.startswith(prefix), line
        rest = line[len(prefix):]
        # LINE:COL: follows for every reader error
        line_no, col, rest = rest.split(":", 2)
        assert line_no.isdigit() and col.isdigit(), line
        return rest.lstrip()


@pytest.fixture
def cli(tmp_path):
    exe = os.environ.get("ROADLOOP_EXE")
    if not exe:
        pytest.fail("ROADLOOP_EXE is not set: run these tests through ctest (python_module)")
    assert os.access(exe, os.X_OK), exe
    return Cli(exe, tmp_path)


def pytest_configure(config):
    # test_dask_example.py starts a Dask LocalCluster (seconds): `-m "not slow"` leaves it out
    config.addinivalue_line("markers", "slow: starts processes or a cluster (seconds)")
