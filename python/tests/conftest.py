"""Shared fixtures of the Python tests: the repository root, the CLI and its CSVs read exactly."""
import csv
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    p = os.environ.get("FLEXMB_CLI") or shutil.which("flexmb") or str(ROOT / "build" / "flexmb")
    if not os.path.exists(p):
        pytest.skip("the flexmb CLI is not found (set FLEXMB_CLI)")
    return p


def read_csv_exact(path):
    """A CSV as {name: array} read by Python's own float() (correctly rounded: the CLI writes
    shortest-round-trip numbers, so this gives back exactly the doubles it computed)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    cols = {n: np.array([float(r[k]) for r in body]) for k, n in enumerate(names)}
    return names, cols


def same_bits(a, b):
    """Equal bit for bit (so -0.0 != 0.0 and NaN == NaN of the same payload)."""
    a, b = np.ascontiguousarray(a, dtype=np.float64), np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


@pytest.fixture(scope="session")
def cli():
    return cli_path()


@pytest.fixture(scope="session")
def run_cli(cli, tmp_path_factory):
    """run_cli(scenario, *args) -> (names, columns) of `flexmb run scenario -o X.csv args`."""
    out = tmp_path_factory.mktemp("cli")
    cache = {}

    def run(scenario, *args):
        key = (str(scenario),) + args
        if key not in cache:
            csv_path = out / ("run%d.csv" % len(cache))
            subprocess.run([cli, "run", str(scenario), "-o", str(csv_path), "-q", *args],
                           check=True)
            cache[key] = (csv_path, read_csv_exact(csv_path))
        return cache[key]

    return run
