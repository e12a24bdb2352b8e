"""Shared by the tests of the Python module: the command-line program built with it (to compare with),
the data folder, short scenario files."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = pathlib.Path(os.environ.get("SEMIACTIVE_DATA_DIR", ROOT / "data"))
SEDAN = DATA / "vehicles" / "sedan.toml"


@pytest.fixture(scope="session")
def cli():
    """Runs `semiactive ARGS...` (the program ctest names in SEMIACTIVE_CLI) and returns its stdout."""
    program = os.environ.get("SEMIACTIVE_CLI", str(ROOT / "build" / "bin" / "semiactive"))
    if not os.path.exists(program):
        pytest.skip(f"the semiactive program is not built ({program})")

    def run(*args, check=True):
        done = subprocess.run([program, *map(str, args)], capture_output=True, text=True, timeout=120)
        if check and done.returncode != 0:
            raise AssertionError(f"semiactive {' '.join(map(str, args))} failed:\n{done.stderr}")
        return done

    run.program = program
    return run


def write_scenarios(folder, duration=0.5):
    """Two short scenarios, noisy sensors, true state: a bump under the left wheels, an ISO C road."""
    folder = pathlib.Path(folder)
    common = (f'vehicle = "{SEDAN}"\nduration = {duration}\n\n[sensors]\nacceleration_noise = 0.05\n'
              'position_noise = 0.0005\nseed = 1\n\n')
    (folder / "bumps.toml").write_text('[scenario]\nname = "bumps"\nspeed_kmh = 72.0\n' + common +
                                       '[[road]]\ntype = "bump"\nstart = 2.0\nlength = 5.0\nheight = 0.05\n'
                                       'tracks = "left"\n')
    (folder / "iso.toml").write_text('[scenario]\nname = "iso"\nspeed_kmh = 50.0\n' + common +
                                     '[[road]]\ntype = "iso"\nclass = "C"\nlength = 120.0\nseed = 3\n')
    return folder / "bumps.toml", folder / "iso.toml"


def physical(metrics):
    """The metrics without the measured controller times (controller_time_*: wall clock, not physics)."""
    return {k: v for k, v in metrics.items() if not k.startswith("controller_time")}
