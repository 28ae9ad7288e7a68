#!/usr/bin/python3
"""pltrack.dask on a LocalCluster of 2 worker processes on loopback: the
outputs of single `pltrack track` runs, byte for byte; a worker killed in
the middle of a task: its recordings are done again, none is lost or
counted twice; a corrupt file gets its error row while the others complete;
a second call keeps what is finished. Run by ctest (tests/python)."""

import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import distributed

import pltrack
import pltrack.dask

BINARY = os.environ["PLTRACK_BINARY"]


def cli(*args):
    subprocess.run([BINARY, *args], check=True)


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Dask(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.rec = os.path.join(cls.tmp.name, "rec")
        os.makedirs(os.path.join(cls.rec, "day1"))
        cls.names = []
        for seed in range(1, 5):
            name = f"day1/flight{seed}.bin"
            cli("simulate", "powerline-flight", "--seed", str(seed), "--duration", "1", "--quiet",
                "--out", os.path.join(cls.rec, name))
            cls.names.append(name)
        for seed in range(1, 3):  # longer ones: a killed worker is in the middle of one
            name = f"dense{seed}.bin"
            cli("simulate", "dense-64", "--seed", str(seed), "--duration", "6", "--quiet", "--out", os.path.join(cls.rec, name))
            cls.names.append(name)
        with open(os.path.join(cls.rec, "corrupt.raw"), "wb") as f:
            f.write(b"% evt 3.0\n% geometry 10x10\n\x01\x90")
        cls.cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                               dashboard_address=None)
        cls.client = distributed.Client(cls.cluster)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.cluster.close()
        cls.tmp.cleanup()

    def check_outputs(self, out, rows):
        by_file = {r["file"]: r for r in rows}
        self.assertEqual(len(rows), len(self.names) + 1)
        for name in self.names:
            path = os.path.join(self.rec, name)
            self.assertIn(by_file[path]["status"], ("ok", "kept"), by_file[path])
            single = os.path.join(self.tmp.name, "single.csv")
            cli("track", path, "--backend", "reference", "--quiet", "--tracks", single)
            self.assertEqual(read(os.path.join(out, name + ".tracks.csv")), read(single), name)
        bad = by_file[os.path.join(self.rec, "corrupt.raw")]
        self.assertEqual(bad["status"], "error")
        self.assertIn("reserved EVT 3.0 word type", bad["error"])
        self.assertFalse(os.path.exists(os.path.join(out, "corrupt.raw.tracks.csv")))
        # The summary table on disk is the one returned, once per recording.
        on_disk = pltrack._pltrack._read_batch_csv(os.path.join(out, "summary.csv"))
        self.assertEqual([r["file"] for r in on_disk], [r["file"] for r in rows])

    def test_outputs_equal_single_runs_and_resume_keeps_them(self):
        out = os.path.join(self.tmp.name, "out1")
        rows = pltrack.dask.track_many([self.rec], out, client=self.client)
        self.check_outputs(out, rows)
        self.assertEqual(sum(r["status"] == "ok" for r in rows), len(self.names))
        stamp = os.path.getmtime(os.path.join(out, "day1/flight1.bin.tracks.csv"))
        again = pltrack.dask.track_many([self.rec], out, client=self.client)
        self.assertEqual(sum(r["status"] == "kept" for r in again), len(self.names))
        self.assertEqual(os.path.getmtime(os.path.join(out, "day1/flight1.bin.tracks.csv")), stamp)
        self.check_outputs(out, again)
        forced = pltrack.dask.track_many([self.rec], out, client=self.client, force=True)
        self.assertEqual(sum(r["status"] == "ok" for r in forced), len(self.names))

    def test_a_killed_worker_s_recordings_are_done_again(self):
        out = os.path.join(self.tmp.name, "out2")
        result = {}
        runner = threading.Thread(target=lambda: result.update(rows=pltrack.dask.track_many([self.rec], out, client=self.client)))
        runner.start()
        killed = None
        deadline = time.time() + 60
        while killed is None and time.time() < deadline and runner.is_alive():
            busy = [w for w, keys in self.client.processing().items() if keys]
            if busy:
                pid = self.client.run(os.getpid, workers=[busy[0]])[busy[0]]
                os.kill(pid, signal.SIGKILL)
                killed = pid
            time.sleep(0.01)
        runner.join(300)
        self.assertFalse(runner.is_alive())
        self.assertIsNotNone(killed, "no worker was busy to kill")
        self.check_outputs(out, result["rows"])
        self.assertEqual(sum(r["status"] == "ok" for r in result["rows"]), len(self.names))


if __name__ == "__main__":
    unittest.main()
