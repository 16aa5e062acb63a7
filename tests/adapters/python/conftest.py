"""Shared helpers of the Python module's tests: the C++ programs they compare against (paths
given by CTest in the environment) and the bundled data."""

import csv
import io
import os
import pathlib
import subprocess

import pytest


def _path(variable):
    value = os.environ.get(variable)
    if not value:
        raise RuntimeError(f"{variable} is not set (CTest sets it; see tests/adapters/python)")
    return pathlib.Path(value)


@pytest.fixture(scope="session")
def data_dir():
    return _path("GAPSTIFF_DATA_DIR")


class Evaluate:
    """The gapstiff-evaluate program."""

    def __init__(self, program):
        self.program = str(program)

    def run(self, *args):
        return subprocess.run(
            [self.program, *map(str, args)], capture_output=True, text=True, timeout=120
        )

    def rows(self, *args):
        """The rows of `--csv` output, as dicts of strings."""
        done = self.run(*args, "--csv")
        assert done.returncode == 0, done.stderr
        return list(csv.DictReader(io.StringIO(done.stdout)))

    def refusal(self, *args):
        """The library's message for a refused input: the program exits with 2 and prints one
        line on stderr, 'gapstiff-evaluate: <message>', and nothing on stdout."""
        done = self.run(*args)
        assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
        assert done.stdout == ""
        lines = done.stderr.splitlines()
        assert len(lines) == 1, done.stderr
        prefix = "gapstiff-evaluate: "
        assert lines[0].startswith(prefix)
        return lines[0][len(prefix):]


@pytest.fixture(scope="session")
def evaluate_program():
    return Evaluate(_path("GAPSTIFF_EVALUATE"))


def _resident_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")


@pytest.fixture(scope="session")
def resident_kib():
    """The process's resident memory, KiB (a function)."""
    return _resident_kib
