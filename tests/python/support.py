"""Shared by the Python tests (run by ctest with /usr/bin/python3 and PYTHONPATH set to the build's
python/ folder): the source tree, the command line, the shared models, temporary folders, skips."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("HEXEMBED_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("HEXEMBED_CLI", os.path.join(SOURCE, "build", "hexembed"))
SHARED = os.environ.get("HEXEMBED_SHARED_DIR", os.path.join(SOURCE, "..", "shared"))
PYRAMID = os.path.join(SOURCE, "examples", "pyramid4.step")
SKIP = 77  # ctest's SKIP_RETURN_CODE for a file whose client program is absent


def write_box_obj(path, size, names):
    """An OBJ box [0, size[0]] x [0, size[1]] x [0, size[2]] whose six faces are groups named
    names = (x min, x max, y min, y max, z min, z max): the importer makes each group a named surface."""
    lx, ly, lz = size
    corners = [(x, y, z) for z in (0, lz) for y in (0, ly) for x in (0, lx)]  # index = x + 2y + 4z (bits)
    faces = [[0, 4, 6, 2], [1, 3, 7, 5], [0, 1, 5, 4], [2, 6, 7, 3], [0, 2, 3, 1], [4, 5, 7, 6]]  # outward
    with open(path, "w") as f:
        for c in corners:
            f.write("v %r %r %r\n" % c)
        for name, q in zip(names, faces):
            f.write(f"g {name}\n")
            f.write("f %d %d %d\n" % (q[0] + 1, q[1] + 1, q[2] + 1))
            f.write("f %d %d %d\n" % (q[0] + 1, q[2] + 1, q[3] + 1))


def temp_dir(test):
    """A fresh folder removed when `test` (a TestCase) ends."""
    d = tempfile.mkdtemp(prefix="hexembed_py_")
    test.addCleanup(shutil.rmtree, d, ignore_errors=True)
    return d


def run(args, **kw):
    """Runs a command; returns the CompletedProcess (text, both streams captured)."""
    return subprocess.run(args, capture_output=True, text=True, **kw)


def cli_error(args):
    """The one error line of `hexembed ARGS...` without its "hexembed: error: " prefix, and the exit code."""
    p = run([CLI] + list(args))
    prefix = "hexembed: error: "
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith(prefix), p.stderr
    return lines[0][len(prefix):], p.returncode


def require_program(name):
    """Exits with SKIP (the whole file skipped, with a message) when `name` is not on PATH."""
    path = shutil.which(name)
    if path is None:
        print(f"skip: {name} not found (the README's install command installs it)")
        sys.exit(SKIP)
    return path


def require_module(test, name):
    """The Python module `name`, or `test` (a TestCase) skipped with a message when it is not installed (the
    README's install command installs every module the tests read files with)."""
    import importlib
    try:
        return importlib.import_module(name)
    except ImportError:
        test.skipTest(f"Python module {name} not found (the README's install command installs it)")


def main():
    """unittest.main, exiting SKIP when every test was skipped."""
    prog = unittest.main(exit=False, verbosity=2)
    r = prog.result
    if r.testsRun and len(r.skipped) == r.testsRun:
        sys.exit(SKIP)
    sys.exit(0 if r.wasSuccessful() else 1)
