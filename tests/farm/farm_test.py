#!/usr/bin/env python3
"""Tests of tools/farm: the same task lists on this machine's cores (suite `local`) and on a
real one-node Slurm cluster started by tools/slurm-local-cluster (suite `slurm`).

    farm_test.py local|slurm --render BIN --source DIR --output DIR

Every image the farm makes is compared byte for byte with the file one local `render` process
writes for the same frame. The slurm suite exits 77 (CTest: skipped) where Slurm or munge is
not installed, unless CI=true: CI must run it, so there it fails instead.
"""

import argparse
import filecmp
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ARGS = None
# Tiny frames, so that 24 of them take seconds even under the sanitizers.
SIZE = ["--width", "32", "--height", "24", "--spp", "2"]
# A frame slow enough (about a second in Release) to be killed in the middle.
SLOW = ["--width", "32", "--height", "24", "--spp", "1000"]
EXIT_SKIP = 77


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    return result.returncode, result.stdout + result.stderr


def farm(*arguments, env=None):
    return run([sys.executable, os.path.join(ARGS.source, "tools", "farm")] + list(arguments), env=env)


def scene():
    return os.path.join(ARGS.source, "scenes", "animated.json")


def fresh(name):
    folder = os.path.join(ARGS.output, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    return folder


def reference_frames(folder, frames, arguments):
    """The frames one local render process writes: {frame: path}."""
    status, output = run([ARGS.render, scene(), "--frames", frames, "-o", os.path.join(folder, "animated.png"), "-q"] + arguments)
    if status != 0:
        raise AssertionError(f"the local reference render failed:\n{output}")
    return {int(name.split(".")[1]): os.path.join(folder, name) for name in os.listdir(folder) if name.endswith(".png")}


def farm_frame(job, frame):
    return os.path.join(job, "frames", f"animated.{frame:04d}.png")


class FarmTestCase(unittest.TestCase):
    def assertSameFile(self, actual, expected):
        self.assertTrue(os.path.exists(actual), f"{actual} was not written")
        self.assertTrue(filecmp.cmp(actual, expected, shallow=False), f"{actual} differs from {expected}")

    def assertSucceeds(self, result, what):
        status, output = result
        self.assertEqual(status, 0, f"{what} failed:\n{output}")
        return output

    def assertNoHiddenFiles(self, job):
        # writeAtomically's temporaries are hidden files beside the output: none may remain.
        for sub in ("frames", "tiles"):
            hidden = [name for name in os.listdir(os.path.join(job, sub)) if name.startswith(".")]
            self.assertEqual(hidden, [], f"{job}/{sub} keeps temporaries")


class LocalWorkers(FarmTestCase):
    def test_tiles_on_local_workers_equal_a_whole_render_and_resubmit_redoes_what_is_missing(self):
        reference = reference_frames(fresh("local-reference"), "2", SIZE)[2]
        job = os.path.join(fresh("local"), "job")
        output = self.assertSucceeds(farm("submit", scene(), "--frames", "2", "--tiles", "3", "--out", job,
                                          "--local-workers", "2", "--render", ARGS.render, "--", *SIZE), "farm submit")
        self.assertIn("merge: 1 task done", output)
        frame = farm_frame(job, 2)
        self.assertSameFile(frame, reference)
        self.assertNoHiddenFiles(job)
        status, output = farm("status", job)
        self.assertEqual(status, 0, output)
        self.assertIn("tasks: 3 tasks: 3 done", output)

        os.remove(os.path.join(job, "tiles", "animated.tile-1-of-3.0002.exr"))
        os.remove(frame)
        status, output = farm("status", job)
        self.assertNotEqual(status, 0, "status must fail while a tile is missing")
        self.assertIn("tasks 1: missing", output)
        output = self.assertSucceeds(farm("resubmit", job, "--local-workers", "1"), "farm resubmit")
        self.assertIn("tasks: 1 task done", output)
        self.assertSameFile(frame, reference)

    def test_without_slurm_submit_says_so(self):
        env = dict(os.environ, PATH="/nonexistent")
        status, output = farm("submit", scene(), "--frames", "0", "--out", os.path.join(fresh("no-slurm"), "job"),
                              "--render", ARGS.render, env=env)
        self.assertEqual(status, 1, output)
        self.assertIn("Slurm is not available here", output)
        self.assertIn("--local-workers", output)

    def test_bad_requests_are_refused(self):
        folder = fresh("bad")
        status, output = farm("submit", scene(), "--frames", "5-2", "--out", os.path.join(folder, "a"), "--local-workers", "1",
                              "--render", ARGS.render)
        self.assertEqual(status, 1, output)
        self.assertIn("--frames", output)
        status, output = farm("submit", scene(), "--tiles", "1000", "--out", os.path.join(folder, "b"), "--local-workers", "1",
                              "--render", ARGS.render)
        self.assertEqual(status, 1, output)
        self.assertIn("--tiles: 1000", output)
        status, output = farm("status", folder)
        self.assertEqual(status, 1, output)
        self.assertIn("not a farm job folder", output)


def start_cluster(folder):
    status, output = run([sys.executable, os.path.join(ARGS.source, "tools", "slurm-local-cluster"), "start", folder])
    if status != 0:
        raise RuntimeError(f"cannot start the Slurm cluster:\n{output}")
    return output.strip().split("=", 1)[1]


def stop_cluster(folder):
    run([sys.executable, os.path.join(ARGS.source, "tools", "slurm-local-cluster"), "stop", folder])


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.01)


class OnSlurm(FarmTestCase):
    """One cluster for the suite; the three submissions run side by side in it."""

    def test_frames_tiles_and_a_killed_task_on_a_one_node_cluster(self):
        folder = fresh("jobs")
        references = reference_frames(fresh("slurm-reference"), "0-23", SIZE)
        slow_reference = reference_frames(fresh("slurm-reference-slow"), "3", SLOW)[3]

        frames_job, tiles_job, killed_job = (os.path.join(folder, name) for name in ("frames", "tiles", "killed"))
        common = ["--render", ARGS.render]
        self.assertSucceeds(farm("submit", scene(), "--frames", "0-23", "--out", frames_job, *common, "--", *SIZE), "submit frames")
        self.assertSucceeds(farm("submit", scene(), "--frames", "0", "--tiles", "4", "--out", tiles_job, *common, "--", *SIZE),
                            "submit tiles")
        self.assertSucceeds(farm("submit", scene(), "--frames", "3", "--out", killed_job, "--checkpoint-every", "10", *common,
                                 "--", *SLOW), "submit the task to kill")

        # Kill the slow task's render once it has saved samples; its runner must try again and
        # resume. Meanwhile its frame must never be seen other than whole.
        pid_file = os.path.join(killed_job, "run", "tasks-0.pid")
        checkpoint = os.path.join(killed_job, "checkpoints", "task-0.0003.ckpt")
        wait_for(lambda: os.path.exists(pid_file) and os.path.exists(checkpoint), 120, "the slow task's first checkpoint")
        os.kill(int(open(pid_file).read()), signal.SIGKILL)
        frame = farm_frame(killed_job, 3)
        def whole_or_absent():
            names = os.listdir(os.path.join(killed_job, "frames"))
            visible = [name for name in names if not name.startswith(".")]
            self.assertIn(visible, ([], ["animated.0003.png"]))
            return bool(visible)
        wait_for(whole_or_absent, 120, "the killed task's frame")
        self.assertSameFile(frame, slow_reference)

        for job in (frames_job, tiles_job, killed_job):
            self.assertSucceeds(farm("wait", job, "--timeout", "240"), f"farm wait {job}")
            self.assertNoHiddenFiles(job)
        log = open(os.path.join(killed_job, "logs", "tasks-0.log")).read()
        self.assertIn("tasks-0 attempt 2", log)
        self.assertIn("resuming from", log)
        self.assertFalse(os.path.exists(checkpoint), "the checkpoint is removed once the frame is written")

        for frame_number, reference in references.items():
            self.assertSameFile(farm_frame(frames_job, frame_number), reference)
        self.assertSameFile(farm_frame(tiles_job, 0), references[0])

        # A frame lost after the fact: resubmit sends that one task only.
        os.remove(farm_frame(frames_job, 7))
        output = self.assertSucceeds(farm("resubmit", frames_job), "farm resubmit")
        self.assertIn("1 task", output)
        self.assertSucceeds(farm("wait", frames_job, "--timeout", "120"), "farm wait after resubmit")
        self.assertSameFile(farm_frame(frames_job, 7), references[7])


def slurm_available():
    return all(shutil.which(name) or shutil.which(name, path="/usr/sbin:/sbin")
               for name in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue"))


def main():
    global ARGS
    parser = argparse.ArgumentParser()
    parser.add_argument("suite", choices=("local", "slurm"))
    parser.add_argument("--render", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--output", required=True)
    ARGS, rest = parser.parse_known_args()
    os.makedirs(ARGS.output, exist_ok=True)
    tests = LocalWorkers if ARGS.suite == "local" else OnSlurm
    suite = unittest.defaultTestLoader.loadTestsFromTestCase(tests)
    if ARGS.suite == "local":
        return 0 if unittest.TextTestRunner(verbosity=2).run(suite).wasSuccessful() else 1

    if not slurm_available():
        if os.environ.get("CI") == "true":
            print("Slurm or munge is not installed and CI=true: the farm tests must run in CI "
                  "(tools/install-deps installs slurm-wlm and munge)", file=sys.stderr)
            return 1
        print("Slurm or munge is not installed (tools/install-deps installs slurm-wlm and munge): skipped", file=sys.stderr)
        return EXIT_SKIP
    # In /tmp: a Unix socket's path (munged's) must be short, and the build folder's may not be.
    cluster = tempfile.mkdtemp(prefix="engine-farm-test-")
    try:
        os.environ["SLURM_CONF"] = start_cluster(cluster)
        return 0 if unittest.TextTestRunner(verbosity=2).run(suite).wasSuccessful() else 1
    finally:
        stop_cluster(cluster)
        shutil.rmtree(cluster, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
