#!/usr/bin/python3
"""The pltrack Python module as a user calls it: read/info give the CLI's
figures, track gives the CLI's tracks, labels and summary (from a file or an
array, in one call or streamed), HDF5 files in the DSEC layout written by
h5py are read and pltrack's are readable by h5py, and bad input raises a
clear error. Run by ctest with PYTHONPATH=build/python, PLTRACK_BINARY and
PLTRACK_SOURCE_DIR set (tests/python/CMakeLists.txt)."""

import json
import os
import subprocess
import tempfile
import threading
import time
import unittest

import numpy as np

import pltrack

BINARY = os.environ["PLTRACK_BINARY"]
DATA = os.environ.get("PLTRACK_DATA_DIR") or os.path.join(os.environ["PLTRACK_SOURCE_DIR"], "..", "shared", "data")

try:
    import h5py
except ImportError:  # python3-h5py is in scripts/install-deps.sh; say so rather than pass
    h5py = None

TEXT = ("1744227144.732712 219 244 0\n"
        "1744227144.732712 0 0 1\n"
        "1744227144.733713 345 259 1\n"
        "1744227145.000000 10 20 0\n")

# Measurements, not results: everything else in a summary is deterministic,
# except the tbb backend's figures that follow the machine's load: the
# batches it tracked solo while other work held the cores, and where there
# were any, the parallel path's work counts (docs/tbb.md, "A busy core").
TIMING = ("wall_s", "events_per_s")
SOLO = "tbb_solo_batches"
PARALLEL_WORK = ("tbb_grid_builds", "tbb_match_chunks", "tbb_new_object_tests")


def cli(*args):
    return subprocess.run([BINARY, *args], check=True, capture_output=True, text=True).stdout


def csv_rows(tracks):
    """The tracks array in the CLI's CSV form (pipeline/recorder.cpp's format)."""
    out = "t_us,id,state,x,y,theta_rad,length_px,vx_px_s,vy_px_s,events\n"
    for r in tracks:
        out += "%d,%d,%s,%.3f,%.3f,%.6f,%.3f,%.3f,%.3f,%d\n" % (
            r["t_us"], r["id"], r["state"], r["x"], r["y"], r["theta_rad"], r["length_px"], r["vx_px_s"],
            r["vy_px_s"], r["events"])
    return out


def labels_csv(labels):
    return "index,label,object\n" + "".join("%d,%s,%d\n" % (i, l, o) for i, (l, o) in enumerate(labels.tolist()))


def deterministic(a, b):
    """Two summaries without what may differ between runs of the same input."""
    drop = TIMING + (SOLO,) + (PARALLEL_WORK if a.get(SOLO, 0) or b.get(SOLO, 0) else ())
    return tuple({k: v for k, v in s.items() if k not in drop} for s in (a, b))


class Tmp(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory(prefix="pltrack-python-")
        self.dir = self._dir.name

    def tearDown(self):
        self._dir.cleanup()

    def file(self, name, content=None):
        path = os.path.join(self.dir, name)
        if content is not None:
            with open(path, "w") as f:
                f.write(content)
        return path


class ReadAndInfo(Tmp):
    def test_read_gives_typed_fields(self):
        ev = pltrack.read(self.file("a.txt", TEXT))
        self.assertEqual(ev.dtype.names, ("t", "x", "y", "p"))
        self.assertEqual([ev.dtype[n] for n in ev.dtype.names],
                         [np.dtype("int64"), np.dtype("uint16"), np.dtype("uint16"), np.dtype("int8")])
        self.assertEqual(ev["t"].tolist(), [1744227144732712, 1744227144732712, 1744227144733713, 1744227145000000])
        self.assertEqual(ev["x"].tolist(), [219, 0, 345, 10])
        self.assertEqual(ev["p"].tolist(), [0, 1, 1, 0])

    def test_info_is_the_cli_info(self):
        path = self.file("a.txt", TEXT)
        self.assertEqual(pltrack.info(path), json.loads(cli("info", path)))
        self.assertEqual(pltrack.info(path, sensor=(640, 480))["width"], 640)
        self.assertEqual(pltrack.info(path, sensor="vga")["height"], 480)

    def test_shared_recordings_give_the_readme_figures(self):
        # ../shared/data/README.md
        want = {"davis346_apriltag.txt": (571266, 211043, 118469679, 78763572),
                "gen4_street_evt3.raw": (219596, 115532, 159113225, 85638051)}
        for name, (n, on, sx, sy) in want.items():
            path = os.path.join(DATA, name)
            if not os.path.exists(path):
                print("skipped (no shared data):", name)
                continue
            ev = pltrack.read(path)
            self.assertEqual((len(ev), int(ev["p"].sum()), int(ev["x"].sum(dtype=np.int64)),
                              int(ev["y"].sum(dtype=np.int64))), (n, on, sx, sy), name)
            info = pltrack.info(path)
            self.assertEqual((info["events"], info["on"], info["sum_x"], info["sum_y"]), (n, on, sx, sy))

    def test_bad_files_raise_input_error_naming_the_file(self):
        missing = self.file("missing.txt")
        with self.assertRaisesRegex(pltrack.InputError, "missing.txt"):
            pltrack.read(missing)
        bad = self.file("bad.txt", "1.0 1 1 1\n0.5 1 1 1\n")
        with self.assertRaisesRegex(pltrack.InputError, "bad.txt: line 2: .*backwards"):
            pltrack.info(bad)
        self.assertTrue(issubclass(pltrack.InputError, ValueError))
        with self.assertRaisesRegex(ValueError, "bad sensor"):
            pltrack.read(self.file("a.txt", TEXT), sensor="nonsense")


@unittest.skipIf(h5py is None, "h5py missing: install python3-h5py (scripts/install-deps.sh)")
class Hdf5(Tmp):
    def write_dsec(self, path, t, x, y, p, t_offset, **dataset_options):
        """A file the way DSEC's tools write one (no sensor attributes)."""
        with h5py.File(path, "w") as f:
            f.create_dataset("events/t", data=np.asarray(t, dtype=np.uint32), **dataset_options)
            f.create_dataset("events/x", data=np.asarray(x, dtype=np.uint16), **dataset_options)
            f.create_dataset("events/y", data=np.asarray(y, dtype=np.uint16), **dataset_options)
            f.create_dataset("events/p", data=np.asarray(p, dtype=np.uint8), **dataset_options)
            f.create_dataset("t_offset", data=np.int64(t_offset))
            f.create_dataset("ms_to_idx", data=np.zeros(1, dtype=np.uint64))

    def test_reads_an_h5py_file(self):
        path = self.file("dsec.h5")
        rng = np.random.default_rng(7)
        n = 200_000  # several of the reader's 65536-event hyperslabs
        t = np.sort(rng.integers(0, 5_000_000, n))
        x, y, p = rng.integers(0, 640, n), rng.integers(0, 480, n), rng.integers(0, 2, n)
        self.write_dsec(path, t, x, y, p, 123_456_789, compression="gzip", chunks=(10_000,))
        ev = pltrack.read(path)
        self.assertEqual(len(ev), n)
        np.testing.assert_array_equal(ev["t"], t + 123_456_789)
        np.testing.assert_array_equal(ev["x"], x)
        np.testing.assert_array_equal(ev["p"], p)
        info = pltrack.info(path)
        self.assertEqual((info["format"], info["width"], info["height"]), ("hdf5", 640, 480))
        self.assertEqual((info["events"], info["on"], info["sum_x"], info["sum_y"]),
                         (n, int(p.sum()), int(x.sum()), int(y.sum())))
        # h5py file -> text through the CLI is the text of the same events.
        cli("convert", "--quiet", path, self.file("back.txt"))
        self.assertEqual(pltrack.info(self.file("back.txt"), sensor=(640, 480))["sum_y"], int(y.sum()))

    def test_pltrack_files_read_in_h5py(self):
        src = self.file("a.txt", TEXT)
        out = self.file("a.h5")
        cli("convert", "--quiet", src, out)
        with h5py.File(out, "r") as f:
            self.assertEqual(f["events/t"].dtype, np.uint32)
            self.assertEqual(f["events/x"].dtype, np.uint16)
            self.assertEqual(f["events/p"].dtype, np.uint8)
            t = f["t_offset"][()] + f["events/t"][:].astype(np.int64)
            self.assertEqual(t.tolist(), pltrack.read(src)["t"].tolist())
            self.assertEqual(f["events/y"][:].tolist(), [244, 0, 259, 20])
            ms = f["ms_to_idx"][:]
            self.assertEqual(ms[0], 0)
            self.assertEqual(ms[1], 2)  # first event at or after 1 ms: the one at 1.001 ms
            self.assertEqual((f.attrs["width"], f.attrs["height"]), (346, 260))
        cli("convert", "--quiet", out, self.file("back.txt"))
        with open(self.file("back.txt")) as f:
            self.assertEqual(f.read(), TEXT)

    def test_broken_files_raise_input_error(self):
        path = self.file("bad.h5")
        self.write_dsec(path, [0, 10, 5], [1, 2, 3], [1, 2, 3], [0, 1, 1], 0)
        with self.assertRaisesRegex(pltrack.InputError, "bad.h5: event 2: .*backwards"):
            pltrack.read(path)
        with h5py.File(self.file("nop.h5"), "w") as f:
            f.create_dataset("events/t", data=np.zeros(3, dtype=np.uint32))
        with self.assertRaisesRegex(pltrack.InputError, "nop.h5: dataset events/x: missing"):
            pltrack.read(self.file("nop.h5"))


def simulated(dir, seconds="3"):
    """A deterministic stream with power lines, made by the CLI's simulator."""
    path = os.path.join(dir, "flight.bin")
    cli("simulate", "powerline-flight", "--seed", "3", "--duration", seconds, "--out", path)
    return path


class Track(Tmp):
    def setUp(self):
        super().setUp()
        self.stream = simulated(self.dir)
        cli("track", "--quiet", self.stream, "--tracks", self.file("t.csv"), "--labels", self.file("l.csv"),
            "--summary", self.file("s.json"))
        with open(self.file("t.csv")) as f:
            self.cli_tracks = f.read()
        with open(self.file("l.csv")) as f:
            self.cli_labels = f.read()
        with open(self.file("s.json")) as f:
            self.cli_summary = json.load(f)

    def test_file_gives_the_cli_outputs(self):
        r = pltrack.track(self.stream)
        self.assertGreater(len(r.tracks), 10, "the simulated flight has lines to track")
        self.assertEqual(csv_rows(r.tracks), self.cli_tracks)
        self.assertEqual(labels_csv(r.labels), self.cli_labels)
        self.assertEqual(*deterministic(r.summary, self.cli_summary))

    def test_array_gives_the_same_tracks(self):
        ev = pltrack.read(self.stream)
        sensor = (self.cli_summary["width"], self.cli_summary["height"])
        r = pltrack.track(ev, sensor=sensor, labels=False)
        self.assertEqual(csv_rows(r.tracks), self.cli_tracks)
        self.assertEqual(len(r.labels), 0)
        self.assertEqual((r.summary["input"], r.summary["format"]), ("events", "numpy"))
        self.assertEqual(r.summary["labels"], self.cli_summary["labels"])
        # Any mapping of integer columns will do.
        columns = {k: ev[k].astype(np.int32) for k in ("t", "x", "y", "p")}
        columns["t"] = ev["t"]
        self.assertEqual(csv_rows(pltrack.track(columns, sensor=sensor).tracks), self.cli_tracks)

    def test_streaming_gives_the_same_rows(self):
        ev = pltrack.read(self.stream)
        tracker = pltrack.Tracker(sensor=(self.cli_summary["width"], self.cli_summary["height"]), labels=True)
        parts = [tracker.push(ev[i:i + 7919]) for i in range(0, len(ev), 7919)]
        self.assertGreater(sum(len(p) > 0 for p in parts), 1, "rows come out while streaming")
        end = tracker.finish()
        self.assertEqual(csv_rows(np.concatenate(parts + [end.tracks])), self.cli_tracks)
        self.assertEqual(labels_csv(end.labels), self.cli_labels)
        self.assertEqual(end.summary["track_rows"], self.cli_summary["track_rows"])
        with self.assertRaisesRegex(ValueError, "already"):
            tracker.push(ev[:1])

    def test_a_failed_push_leaves_the_tracker_as_it_was(self):
        ev = pltrack.read(self.stream)
        sensor = (self.cli_summary["width"], self.cli_summary["height"])
        tracker = pltrack.Tracker(sensor=sensor, labels=True)
        half = len(ev) // 2
        parts = [tracker.push(ev[:half])]
        bad = ev[half:half + 1000].copy()
        bad["t"][600] = bad["t"][599] - 1  # back in time, after 600 good events
        with self.assertRaisesRegex(pltrack.InputError, f"event {half + 600}: .*backwards"):
            tracker.push(bad)
        bad = ev[half:half + 1000].copy()
        bad["x"][10] = 4000
        with self.assertRaisesRegex(pltrack.InputError, f"event {half + 10}: .*outside"):
            tracker.push(bad)
        # Nothing of the failed calls counts: the rest gives the CLI's rows and labels.
        parts.append(tracker.push(ev[half:]))
        end = tracker.finish()
        self.assertEqual(csv_rows(np.concatenate(parts + [end.tracks])), self.cli_tracks)
        self.assertEqual(labels_csv(end.labels), self.cli_labels)

    def test_parameters_as_in_the_cli(self):
        cli("track", "--quiet", self.stream, "--set", "line_reach_px=8", "--no-hibernation",
            "--tracks", self.file("t2.csv"))
        with open(self.file("t2.csv")) as f:
            want = f.read()
        self.assertNotEqual(want, self.cli_tracks, "the parameters change the tracks")
        self.assertEqual(csv_rows(pltrack.track(self.stream, line_reach_px=8, hibernation=False).tracks), want)
        self.assertEqual(csv_rows(pltrack.track(self.stream, params={"line_reach_px": 8, "hibernation": False}).tracks),
                         want)
        with open(self.file("p.json"), "w") as f:
            json.dump({"line_reach_px": 8}, f)
        self.assertEqual(pltrack.track(self.stream, params=self.file("p.json"), hibernation=False).summary["params"],
                         pltrack.track(self.stream, line_reach_px=8, hibernation=False).summary["params"])
        with self.assertRaisesRegex(ValueError, "unknown parameter"):
            pltrack.track(self.stream, no_such_parameter=1)

    def test_preset_as_in_the_cli(self):
        cli("track", "--quiet", self.stream, "--preset", "robust", "--set", "line_reach_px=8",
            "--tracks", self.file("t3.csv"), "--summary", self.file("s3.json"))
        with open(self.file("t3.csv")) as f:
            want = f.read()
        with open(self.file("s3.json")) as f:
            want_params = json.load(f)["params"]
        r = pltrack.track(self.stream, preset="robust", line_reach_px=8)
        self.assertEqual(r.summary["params"], want_params)
        self.assertNotEqual(want_params, self.cli_summary["params"], "robust is not the paper preset")
        self.assertEqual(csv_rows(r.tracks), want)
        tracker = pltrack.Tracker(sensor=(self.cli_summary["width"], self.cli_summary["height"]), preset="robust",
                                  line_reach_px=8)
        rows = tracker.push(pltrack.read(self.stream))
        self.assertEqual(csv_rows(np.concatenate([rows, tracker.finish().tracks])), want)
        with self.assertRaisesRegex(ValueError, "robust"):
            pltrack.track(self.stream, preset="fast")

    def test_bad_events_raise_input_error(self):
        ev = pltrack.read(self.stream)[:100].copy()
        ev["t"][50] = ev["t"][49] - 1
        with self.assertRaisesRegex(pltrack.InputError, "events: event 50: .*backwards"):
            pltrack.track(ev, sensor=(640, 480))
        tracker = pltrack.Tracker(sensor=(2, 2))
        with self.assertRaisesRegex(pltrack.InputError, "events: event 0: .*outside the 2x2 sensor"):
            tracker.push(np.array([(0, 5, 0, 1)], dtype=ev.dtype))
        with self.assertRaisesRegex(pltrack.InputError, "event 1: polarity 3"):
            pltrack.track({"t": [0, 1], "x": [0, 0], "y": [0, 0], "p": [1, 3]})
        with self.assertRaisesRegex(TypeError, "integers"):
            pltrack.track({"t": [0.5], "x": [0], "y": [0], "p": [1]})
        with self.assertRaisesRegex(TypeError, "no field \"p\""):
            pltrack.track({"t": [0], "x": [0], "y": [0]})

    def test_other_threads_run_while_tracking(self):
        # With the GIL held for the whole run the main thread would stall
        # for as long as the run takes; released, it only waits a switch
        # interval at a time. 40 s of flight: the run must take well over
        # 0.1 s also on a fast machine (a 10 s flight tracks in ~0.07 s now).
        stream = simulated(self.dir, "40")
        span = {}

        def run():
            start = time.perf_counter()
            pltrack.track(stream, labels=False)
            span["s"] = time.perf_counter() - start

        worker = threading.Thread(target=run)
        last = time.perf_counter()
        longest = 0.0
        worker.start()
        while worker.is_alive():
            now = time.perf_counter()
            longest = max(longest, now - last)
            last = now
        worker.join()
        self.assertGreater(span["s"], 0.1, "the run is long enough to tell")
        self.assertLess(longest, span["s"] / 3)


if __name__ == "__main__":
    unittest.main(verbosity=2)
