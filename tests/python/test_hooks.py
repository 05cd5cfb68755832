"""The progress and cancel hooks of hexembed.mesh (python/hooks.cpp): the callback's calls, cancel by
returning False, the callback's exception raised as it was, Ctrl-C, the GIL released while meshing (another
Python thread runs), the same mesh with 1 and 2 threads."""

import signal
import subprocess
import sys
import threading
import unittest

import numpy as np

import hexembed
import support


class Hooks(unittest.TestCase):
    def test_progress_calls(self):
        calls = []
        main = threading.get_ident()
        m = hexembed.mesh(support.PYRAMID, cells=8, stage="base",
                          progress=lambda stage, f: calls.append((stage, f, threading.get_ident())))
        self.assertTrue(m.ok)
        self.assertGreater(len(calls), 3)
        stages = [c[0] for c in calls]
        self.assertIn("import", " ".join(stages))
        for stage, f, _ in calls:
            self.assertTrue(0.0 <= f <= 1.0, (stage, f))
        # Within a run of one stage, fractions never go back.
        for (s0, f0, _), (s1, f1, _) in zip(calls, calls[1:]):
            if s0 == s1:
                self.assertGreaterEqual(f1, f0)
        print(f"{len(calls)} progress calls, {len({c[2] for c in calls} - {main})} other threads")

    def test_cancel(self):
        with self.assertRaises(hexembed.Cancelled) as e:
            hexembed.mesh(support.PYRAMID, cells=8, progress=lambda stage, f: False)
        self.assertEqual(str(e.exception), "cancelled")

    def test_callback_exception(self):
        def bad(stage, f):
            raise ZeroDivisionError("from the callback")
        with self.assertRaisesRegex(ZeroDivisionError, "from the callback"):
            hexembed.mesh(support.PYRAMID, cells=8, progress=bad)

    def test_ctrl_c(self):
        """SIGINT during a run stops it with KeyboardInterrupt (the hooks let Python handle signals)."""
        # The signal is sent once the run reports its embedding (past the import), on a mesh that
        # takes seconds more to finish.
        child = ("import sys, hexembed\n"
                 "seen = []\n"
                 "def progress(stage, f):\n"
                 "    if stage.startswith('embed') and not seen:\n"
                 "        seen.append(stage)\n"
                 "        print('embedding', flush=True)\n"
                 "try:\n"
                 "    hexembed.mesh(sys.argv[1], cells=60, progress=progress)\n"
                 "    print('finished')\n"
                 "except KeyboardInterrupt:\n"
                 "    print('interrupted')\n")
        p = subprocess.Popen([sys.executable, "-c", child, support.PYRAMID], stdout=subprocess.PIPE, text=True)
        self.assertEqual(p.stdout.readline().strip(), "embedding")
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
        self.assertEqual(out.strip(), "interrupted")

    def test_gil_released(self):
        """Another Python thread runs while a mesh is being made."""
        done = threading.Event()
        result = {}

        def work():  # with a callback, which takes the GIL on this (not the main) thread
            result["m"] = hexembed.mesh(support.PYRAMID, cells=10, stage="base", threads=1,
                                        progress=lambda stage, f: result.setdefault("calls", []).append(stage))
            done.set()

        t = threading.Thread(target=work)
        ticks = 0
        t.start()
        while not done.is_set():
            ticks += 1
        t.join()
        self.assertTrue(result["m"].ok)
        self.assertGreater(len(result["calls"]), 3)
        self.assertGreater(ticks, 10000, "the main thread barely ran while meshing")

    def test_threads_same_mesh(self):
        a = hexembed.mesh(support.PYRAMID, cells=8, stage="base", threads=1)
        b = hexembed.mesh(support.PYRAMID, cells=8, stage="base", threads=2)
        self.assertTrue(np.array_equal(a.nodes, b.nodes))
        self.assertTrue(np.array_equal(a.hexes, b.hexes))
        with self.assertRaises(ValueError):
            hexembed.mesh(support.PYRAMID, threads=-1)


if __name__ == "__main__":
    support.main()
