#!/usr/bin/env python3
"""The real 360-degree rig end to end: converts the first frames of the shared PandaSet piece (half size) and
its fastest frames (full size) with scripts/pandaset_to_pdlvo.py and runs pdlvo_run on them, asserting every
frame tracked and the ATE against the ground truth.

Usage: test_pandaset_tracking.py PDLVO_RUN  (the pdlvo_run executable; ctest passes it)
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "pandaset_to_pdlvo.py")
SHARED = os.environ.get("PDLVO_SHARED_DIR") or os.path.join(ROOT, "..", "shared")
REAL = os.path.normpath(os.path.join(SHARED, "data", "pandaset_002"))
PDLVO_RUN = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bin", "pdlvo_run")
FRAMES = 12  # 1.2 s, the car accelerating from rest to about 2.5 m/s


@unittest.skipUnless(os.path.isdir(REAL), f"the real PandaSet piece is not at {REAL} (see docs/datasets.md, PandaSet)")
class PandasetTracking(unittest.TestCase):
    def convert_and_run(self, what, convert_flags, run_flags):
        """Converts frames of the real piece, runs pdlvo_run on them, prints and returns its metrics.json."""
        with tempfile.TemporaryDirectory(prefix="pdlvo_pandaset_") as tmp:
            seq = os.path.join(tmp, "seq")
            subprocess.run([sys.executable, SCRIPT, f"--sequence={REAL}", f"--out={seq}"] + convert_flags,
                           check=True, stdout=subprocess.DEVNULL)
            out = os.path.join(tmp, "out")
            run = subprocess.run([PDLVO_RUN, f"--sequence={seq}", f"--out={out}"] + run_flags,
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            with open(os.path.join(out, "metrics.json")) as f:
                metrics = json.load(f)
        print(f"PandaSet {what}: {metrics['tracked_frames']}/{metrics['frames']} tracked, "
              f"ATE {metrics['ate_rmse_m']:.4f} m ({metrics['ate_percent']:.2f}% of {metrics['gt_path_length_m']:.2f} m)")
        return metrics

    def test_first_frames_at_half_size_track_to_centimetres(self):
        metrics = self.convert_and_run(f"frames 0-{FRAMES - 1} at half size",
                                       ["--downscale=2", f"--frames=0:{FRAMES - 1}"], [])
        self.assertEqual(metrics["frames"], FRAMES)
        self.assertEqual(metrics["tracked_frames"], FRAMES)
        self.assertLess(metrics["ate_rmse_m"], 0.03)
        # The LiDAR gives the scale: the path is not shrunk or stretched.
        estimated = metrics["path_length_m"]
        self.assertLess(abs(estimated - metrics["gt_path_length_m"]), 0.05 * metrics["gt_path_length_m"])

    def test_fastest_frames_at_full_size_track_from_a_moving_start(self):
        # Frames 24-35, 4-5 m/s, starting in motion: the cameras fire 19-100 ms before the frame time, so the
        # body is estimated at the middle of those times and its poses are moved back to the frame time (the
        # first one once the motion is known). Before that the last frame was lost (63.6% inliers over all
        # blocks, 69% over the same-camera ones) and the ATE was 1.5 cm; with the first pose left where the
        # body was estimated, 5.7 cm.
        metrics = self.convert_and_run("frames 24-35 at full size", ["--frames=24:35"], ["--sequential"])
        self.assertEqual(metrics["frames"], 12)
        self.assertEqual(metrics["tracked_frames"], 12)
        self.assertLess(metrics["ate_rmse_m"], 0.02)


if __name__ == "__main__":
    unittest.main()
