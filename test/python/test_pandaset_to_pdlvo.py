#!/usr/bin/env python3
"""Tests of scripts/pandaset_to_pdlvo.py: a small synthetic PandaSet-layout sequence with known poses,
extrinsics, time offsets and points, the error cases, and (when present) the real PandaSet 002 piece.

Run: python3 test/python/test_pandaset_to_pdlvo.py  (from anywhere; paths are found from this file).
"""

import gzip
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "pandaset_to_pdlvo.py")
SHARED = os.environ.get("PDLVO_SHARED_DIR") or os.path.join(ROOT, "..", "shared")
REAL = os.path.normpath(os.path.join(SHARED, "data", "pandaset_002"))

try:
    import numpy as np
    import pandas as pd
    import cv2
except ImportError:
    # The Debian packages live with the system interpreter; another python3 first on PATH lacks them.
    system = "/usr/bin/python3"
    if (os.environ.get("PANDASET_TEST_REEXEC") != "1" and os.path.exists(system)
            and os.path.realpath(sys.executable) != os.path.realpath(system)):
        os.environ["PANDASET_TEST_REEXEC"] = "1"
        os.execv(system, [system, os.path.abspath(__file__)] + sys.argv[1:])
    raise

# ----------------------------------------------------------------------------------------------------------
# Rotations of the test's own (quaternions [w, x, y, z]), independent of the converter's code.


def q_mul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def q_exp(rotvec):
    angle = np.linalg.norm(rotvec)
    if angle < 1e-15:
        return np.array([1.0, 0.0, 0.0, 0.0])
    return np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * np.asarray(rotvec) / angle])


def q_matrix(q):
    w, x, y, z = np.asarray(q) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def angle_between(Ra, Rb):
    c = (np.trace(Ra.T @ Rb) - 1) / 2
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


class Trajectory:
    """LiDAR poses with a constant world velocity and a constant body rotation rate in each segment
    between frames (the converter's interpolation model), extended at the ends by the end segments."""

    def __init__(self, times, velocities, rates, q0, p0):
        self.times = np.asarray(times)
        self.v = velocities
        self.w = rates
        self.q = [np.asarray(q0, dtype=float)]
        self.p = [np.asarray(p0, dtype=float)]
        for i in range(len(times) - 1):
            dt = times[i + 1] - times[i]
            self.q.append(q_mul(self.q[i], q_exp(self.w[i] * dt)))
            self.p.append(self.p[i] + self.v[i] * dt)

    def at(self, t):
        i = int(np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2))
        s = t - self.times[i]
        return q_mul(self.q[i], q_exp(self.w[i] * s)), self.p[i] + self.v[i] * s

    def matrix_at(self, t):
        q, p = self.at(t)
        T = np.eye(4)
        T[:3, :3] = q_matrix(q)
        T[:3, 3] = p
        return T


def transform(R, p):
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def matrix_to_quat(R):
    """[w, x, y, z] of a rotation matrix: the dominant eigenvector of Bar-Itzhack's symmetric 4x4 matrix."""
    m = R
    K = np.array([[m[0, 0] - m[1, 1] - m[2, 2], m[1, 0] + m[0, 1], m[2, 0] + m[0, 2], m[2, 1] - m[1, 2]],
                  [m[1, 0] + m[0, 1], m[1, 1] - m[0, 0] - m[2, 2], m[2, 1] + m[1, 2], m[0, 2] - m[2, 0]],
                  [m[2, 0] + m[0, 2], m[2, 1] + m[1, 2], m[2, 2] - m[0, 0] - m[1, 1], m[1, 0] - m[0, 1]],
                  [m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1], m[0, 0] + m[1, 1] + m[2, 2]]]) / 3.0
    values, vectors = np.linalg.eigh(K)
    x, y, z, w = vectors[:, np.argmax(values)]
    q = np.array([w, x, y, z])
    return q if w >= 0 else -q


def pose_json(q, p):
    return {"position": {"x": p[0], "y": p[1], "z": p[2]}, "heading": {"w": q[0], "x": q[1], "y": q[2], "z": q[3]}}


# ----------------------------------------------------------------------------------------------------------
# The synthetic sequence

NUM_FRAMES = 6
T0 = 1557539958.5
POINTS = 400
OTHER_SENSOR_POINTS = 60
EGO_ROWS = 16  # the back camera's lowest rows show the (static) ego vehicle

CAMERAS = {
    # name: (width, height, fx, fy, cx, cy, time offset s, extrinsic rotation vector, extrinsic translation)
    "front_camera": (96, 64, 80.0, 81.0, 47.3, 31.6, -0.050, [-1.55, 0.02, 0.01], [0.01, 0.85, 1.80]),
    "back_camera": (97, 65, 50.0, 50.5, 48.1, 32.2, -0.100, [1.2, -1.2, 1.2], [0.03, -0.25, 1.65]),
    "left_camera": (96, 64, 52.0, 52.0, 47.0, 32.0, -0.081, [-1.2, -1.2, -1.2], [-0.53, 0.55, 1.58]),
}


def build_synthetic(folder, rng_seed=7):
    """Writes a PandaSet-layout sequence into folder and returns what is known about it."""
    rng = np.random.default_rng(rng_seed)
    times = T0 + np.concatenate([[0.0], np.cumsum(0.1 + rng.uniform(-0.0005, 0.0005, NUM_FRAMES - 1))])
    velocities = [np.array([0.3, 3.0, 0.02]) + rng.normal(0, 0.4, 3) for _ in range(NUM_FRAMES - 1)]
    rates = [np.array([0.02, -0.03, 0.25]) + rng.normal(0, 0.1, 3) for _ in range(NUM_FRAMES - 1)]
    q0 = q_mul(q_exp([0.0, 0.0, -0.79]), q_exp([0.01, 0.03, 0.0]))
    traj = Trajectory(times, velocities, rates, q0, [10.0, -5.0, 0.3])

    os.makedirs(os.path.join(folder, "lidar"))
    os.makedirs(os.path.join(folder, "meta"))
    with open(os.path.join(folder, "lidar", "timestamps.json"), "w") as f:
        json.dump([float(t) for t in times], f)
    with open(os.path.join(folder, "lidar", "poses.json"), "w") as f:
        json.dump([pose_json(traj.q[k], traj.p[k]) for k in range(NUM_FRAMES)], f)
    with open(os.path.join(folder, "meta", "timestamps.json"), "w") as f:
        json.dump([float(t) for t in times], f)

    known = {"times": times, "traj": traj, "cameras": {}, "points": []}
    for name, (w, h, fx, fy, cx, cy, offset, rotvec, trans) in CAMERAS.items():
        cam_dir = os.path.join(folder, "camera", name)
        os.makedirs(cam_dir)
        T_lc = transform(q_matrix(q_exp(rotvec)), trans)
        cam_times = times + offset + rng.uniform(-0.0002, 0.0002, NUM_FRAMES)
        poses = []
        for k in range(NUM_FRAMES):
            T_wc = traj.matrix_at(cam_times[k]) @ T_lc
            poses.append(pose_json(matrix_to_quat(T_wc[:3, :3]), T_wc[:3, 3]))
        with open(os.path.join(cam_dir, "poses.json"), "w") as f:
            json.dump(poses, f)
        with open(os.path.join(cam_dir, "timestamps.json"), "w") as f:
            json.dump([float(t) for t in cam_times], f)
        with open(os.path.join(cam_dir, "intrinsics.json"), "w") as f:
            json.dump({"fx": fx, "fy": fy, "cx": cx, "cy": cy}, f)
        ego = (np.full((EGO_ROWS, w), 225.0) + 20.0 * (np.arange(w) % 12 < 3)).astype(np.float32)
        for k in range(NUM_FRAMES):
            # The scene changes from frame to frame (the rig moves); smooth texture compresses well.
            scene = cv2.GaussianBlur(rng.uniform(0, 255, (h, w)).astype(np.float32), (0, 0), 1.2)
            scene = np.clip((scene - scene.mean()) * 3.0 + 100.0, 0, 255)
            if name == "back_camera":
                scene[h - EGO_ROWS:] = ego
            gray = scene.astype(np.uint8)
            cv2.imwrite(os.path.join(cam_dir, f"{k:02d}.jpg"), cv2.merge([gray, gray, gray]),
                        [cv2.IMWRITE_JPEG_QUALITY, 95])
        known["cameras"][name] = {"T_lc": T_lc, "offset": float(np.mean(cam_times - times)),
                                  "K": (fx, fy, cx, cy), "size": (w, h)}

    for k in range(NUM_FRAMES):
        t = np.sort(times[k] + rng.uniform(-0.1014, 0.0015, POINTS))
        p_l = rng.uniform([-30, -30, -2], [30, 30, 5], (POINTS, 3))
        p_w = np.empty_like(p_l)
        for j in range(POINTS):
            T = traj.matrix_at(t[j])
            p_w[j] = T[:3, :3] @ p_l[j] + T[:3, 3]
        intensity = rng.integers(0, 256, POINTS).astype(np.float32)
        df = pd.DataFrame({"x": p_w[:, 0].astype(np.float32), "y": p_w[:, 1].astype(np.float32),
                           "z": p_w[:, 2].astype(np.float32), "i": intensity, "t": t,
                           "d": np.zeros(POINTS, dtype=np.int64)})
        other = pd.DataFrame({"x": np.full(OTHER_SENSOR_POINTS, 999.0, np.float32),
                              "y": np.full(OTHER_SENSOR_POINTS, 999.0, np.float32),
                              "z": np.full(OTHER_SENSOR_POINTS, 999.0, np.float32),
                              "i": np.zeros(OTHER_SENSOR_POINTS, np.float32),
                              "t": np.full(OTHER_SENSOR_POINTS, times[k]),
                              "d": np.ones(OTHER_SENSOR_POINTS, dtype=np.int64)})
        order = rng.permutation(POINTS + OTHER_SENSOR_POINTS)  # the two sensors' rows interleaved
        both = pd.concat([df, other], ignore_index=True).iloc[order]
        both.index = pd.RangeIndex(len(both), name="index")
        both.to_pickle(os.path.join(folder, "lidar", f"{k:02d}.pkl.gz"))
        rows = order[order < POINTS]  # the d == 0 rows in file order, which the scan must keep
        known["points"].append({"p_l": p_l[rows], "t": t[rows] - times[k], "i": intensity[rows]})
    return known


# ----------------------------------------------------------------------------------------------------------
# Reading the outputs


def parse_simple_yaml(text):
    """Reads the YAML subset the converter writes: top-level keys, one list of maps ("  - key: value",
    "    key: value") or one nested map ("  key: value"); every value is JSON."""
    out, current_list, current_map = {}, None, None
    for line in text.splitlines():
        if not line.strip():
            continue
        m = re.fullmatch(r"(\w+):\s*(.*)", line)
        if m:
            key, value = m.groups()
            if value:
                out[key] = json.loads(value)
                current_list = current_map = None
            else:
                out[key] = None
                current_list, current_map = key, None
            continue
        m = re.fullmatch(r"  - (\w+): (.*)", line)
        if m:
            if not isinstance(out[current_list], list):
                out[current_list] = []
            current_map = {m.group(1): json.loads(m.group(2))}
            out[current_list].append(current_map)
            continue
        m = re.fullmatch(r"    (\w+): (.*)", line)
        if m:
            current_map[m.group(1)] = json.loads(m.group(2))
            continue
        m = re.fullmatch(r"  (\w+): (.*)", line)
        if m:
            if out[current_list] is None:
                out[current_list] = {}
            out[current_list][m.group(1)] = json.loads(m.group(2))
            continue
        raise ValueError(f"unexpected line {line!r}")
    return out


def read_yaml(path):
    with open(path) as f:
        text = f.read()
    data = parse_simple_yaml(text)
    try:
        import yaml  # when available, the file must also be what a real YAML parser reads
    except ImportError:
        return data
    assert yaml.safe_load(text) == data, path
    return data


EXPECTED_PCD_HEADER = ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                       "FIELDS x y z intensity t\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
                       "WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n")


def read_pcd(path):
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"DATA binary\n") + len(b"DATA binary\n")
    header = data[:end].decode("ascii")
    n = int(re.search(r"POINTS (\d+)", header).group(1))
    assert header == EXPECTED_PCD_HEADER.format(n=n), header
    values = np.frombuffer(data[end:], dtype="<f4")
    assert values.size == 5 * n, (values.size, n)
    return values.reshape(n, 5)


def read_tum(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append(line.split())
    return rows


def run(args):
    result = subprocess.run([sys.executable, SCRIPT] + args, capture_output=True, text=True, timeout=600)
    return result.returncode, result.stdout, result.stderr


def error_lines(stderr):
    return [line for line in stderr.splitlines() if line.startswith("pandaset_to_pdlvo: error:")]


# ----------------------------------------------------------------------------------------------------------


class SyntheticConversion(unittest.TestCase):
    """One conversion at full and one at half size of the synthetic sequence, checked against the truth."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pandaset_test_")
        cls.addClassCleanup(shutil.rmtree, cls.tmp, True)
        cls.seq = os.path.join(cls.tmp, "002")
        cls.known = build_synthetic(cls.seq)
        cls.cameras = ["front_camera", "back_camera", "left_camera"]
        cls.out1 = os.path.join(cls.tmp, "out1")
        cls.out2 = os.path.join(cls.tmp, "out2")
        for out, ds in ((cls.out1, 1), (cls.out2, 2)):
            rc, stdout, stderr = run([f"--sequence={cls.seq}", f"--out={out}", "--cameras=" + ",".join(cls.cameras),
                                      f"--downscale={ds}"])
            if rc != 0:
                raise AssertionError(f"conversion failed ({rc}):\n{stdout}\n{stderr}")
        cls.rig1 = read_yaml(os.path.join(cls.out1, "rig.yaml"))
        cls.rig2 = read_yaml(os.path.join(cls.out2, "rig.yaml"))

    def test_rig_order_intrinsics_and_lidar(self):
        self.assertEqual([c["name"] for c in self.rig1["cameras"]], self.cameras)
        for cam in self.rig1["cameras"]:
            w, h = self.known["cameras"][cam["name"]]["size"]
            fx, fy, cx, cy = self.known["cameras"][cam["name"]]["K"]
            self.assertEqual((cam["width"], cam["height"]), (w, h))
            self.assertEqual((cam["fx"], cam["fy"], cam["cx"], cam["cy"]), (fx, fy, cx, cy))
        np.testing.assert_array_equal(np.array(self.rig1["lidar"]["T_body_lidar"]).reshape(4, 4), np.eye(4))

    def test_extrinsics_recovered(self):
        for cam in self.rig1["cameras"]:
            T = np.array(cam["T_body_cam"]).reshape(4, 4)
            T_true = self.known["cameras"][cam["name"]]["T_lc"]
            np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
            np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
            self.assertLess(np.linalg.norm(T[:3, 3] - T_true[:3, 3]), 1e-6, cam["name"])
            self.assertLess(angle_between(T[:3, :3], T_true[:3, :3]), 1e-7, cam["name"])

    def test_time_offsets_recovered(self):
        for cam in self.rig1["cameras"]:
            self.assertAlmostEqual(cam["time_offset_s"], self.known["cameras"][cam["name"]]["offset"], delta=1e-6)

    def test_calibration_statistics_in_meta(self):
        meta = read_yaml(os.path.join(self.out1, "meta.yaml"))
        self.assertTrue(meta["generator"].startswith("pandaset_to_pdlvo"))
        self.assertEqual(meta["cameras"], self.cameras)
        self.assertEqual(meta["downscale"], 1)
        for c in meta["calibration"]:
            self.assertLess(c["extrinsic_spread_cm"], 1e-3)  # exact model: only rounding
            self.assertGreater(c["extrinsic_spread_cm_no_interpolation"], 1.0)  # the rig moves ~3 m/s

    def test_frames_and_ground_truth_relative_to_frame_0(self):
        with open(os.path.join(self.out1, "frames.csv")) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], "index,timestamp")
        rows = [line.split(",") for line in lines[1:]]
        self.assertEqual([int(r[0]) for r in rows], list(range(NUM_FRAMES)))
        np.testing.assert_allclose([float(r[1]) for r in rows], self.known["times"], atol=1e-6, rtol=0)
        tum = read_tum(os.path.join(self.out1, "groundtruth.tum"))
        self.assertEqual([r[0] for r in tum], [r[1] for r in rows])  # the same timestamps, as text
        traj = self.known["traj"]
        T0_inv = np.linalg.inv(traj.matrix_at(self.known["times"][0]))
        for k, r in enumerate(tum):
            v = np.array([float(x) for x in r[1:]])
            T = transform(q_matrix([v[6], v[3], v[4], v[5]]), v[:3])
            T_true = T0_inv @ traj.matrix_at(self.known["times"][k])
            np.testing.assert_allclose(T[:3, 3], T_true[:3, 3], atol=1e-9)
            self.assertLess(angle_between(T[:3, :3], T_true[:3, :3]), 1e-8)
            self.assertGreaterEqual(v[6], 0.0)
        np.testing.assert_array_equal([float(x) for x in tum[0][1:]], [0, 0, 0, 0, 0, 0, 1])

    def test_scans_in_lidar_frame_at_point_time(self):
        for k in range(NUM_FRAMES):
            scan = read_pcd(os.path.join(self.out1, "lidar", f"{k:06d}.pcd"))
            truth = self.known["points"][k]
            self.assertEqual(len(scan), POINTS)  # the other sensor's rows (d == 1) are dropped
            np.testing.assert_allclose(scan[:, :3], truth["p_l"], atol=2e-4, rtol=0)
            np.testing.assert_array_equal(scan[:, 3], truth["i"])
            np.testing.assert_allclose(scan[:, 4], truth["t"], atol=1e-6, rtol=0)

    def test_full_size_images_are_the_original_bytes(self):
        for i, name in enumerate(self.cameras):
            for k in range(NUM_FRAMES):
                with open(os.path.join(self.seq, "camera", name, f"{k:02d}.jpg"), "rb") as f:
                    source = f.read()
                with open(os.path.join(self.out1, f"cam{i}", f"{k:06d}.jpg"), "rb") as f:
                    self.assertEqual(f.read(), source)

    def test_downscale_intrinsics_follow_pixel_centre_formula(self):
        for cam in self.rig2["cameras"]:
            w, h = self.known["cameras"][cam["name"]]["size"]
            fx, fy, cx, cy = self.known["cameras"][cam["name"]]["K"]
            self.assertEqual((cam["width"], cam["height"]), (w // 2, h // 2))
            self.assertAlmostEqual(cam["fx"], fx / 2, places=12)
            self.assertAlmostEqual(cam["fy"], fy / 2, places=12)
            self.assertAlmostEqual(cam["cx"], (cx + 0.5) / 2 - 0.5, places=12)
            self.assertAlmostEqual(cam["cy"], (cy + 0.5) / 2 - 0.5, places=12)
        # Extrinsics and time offsets do not depend on the image size.
        for a, b in zip(self.rig1["cameras"], self.rig2["cameras"]):
            self.assertEqual(a["T_body_cam"], b["T_body_cam"])
            self.assertEqual(a["time_offset_s"], b["time_offset_s"])

    def test_downscale_images_are_2x2_means(self):
        for i, name in enumerate(self.cameras):
            w, h = self.known["cameras"][name]["size"]
            source = cv2.imread(os.path.join(self.seq, "camera", name, "03.jpg"), cv2.IMREAD_GRAYSCALE)
            image = cv2.imread(os.path.join(self.out2, f"cam{i}", "000003.jpg"), cv2.IMREAD_UNCHANGED)
            self.assertEqual(image.shape, (h // 2, w // 2))  # written as grayscale
            s = source.astype(np.float64)
            mean = s[:2 * (h // 2), :2 * (w // 2)].reshape(h // 2, 2, w // 2, 2).mean(axis=(1, 3))
            shifted = s[1:2 * (h // 2) - 1, 1:2 * (w // 2) - 1].reshape(h // 2 - 1, 2, w // 2 - 1, 2).mean(axis=(1, 3))
            err = np.abs(image - mean).mean()
            err_shifted = np.abs(image[:-1, :-1] - shifted).mean()
            self.assertLess(err, 2.0, name)  # JPEG quality 95
            self.assertLess(2 * err, err_shifted, name)  # and the blocks are the right ones

    def test_ego_vehicle_mask(self):
        for rig, out, ds in ((self.rig1, self.out1, 1), (self.rig2, self.out2, 2)):
            by_name = {c["name"]: c for c in rig["cameras"]}
            self.assertNotIn("mask", by_name["front_camera"])
            self.assertNotIn("mask", by_name["left_camera"])
            self.assertEqual(by_name["back_camera"]["mask"], "mask_back_camera.png")
            self.assertFalse(os.path.exists(os.path.join(out, "mask_front_camera.png")))
            mask = cv2.imread(os.path.join(out, "mask_back_camera.png"), cv2.IMREAD_UNCHANGED)
            w, h = self.known["cameras"]["back_camera"]["size"]
            self.assertEqual(mask.shape, (h // ds, w // ds))
            self.assertEqual(mask.dtype, np.uint8)
            self.assertEqual(set(np.unique(mask)), {0, 255})
            ego_top = (h - EGO_ROWS) // ds
            self.assertTrue(np.all(mask[ego_top:] == 0), f"downscale {ds}: the ego rows must be masked")
            self.assertTrue(np.all(mask[:ego_top - 3] == 255), f"downscale {ds}: the scene must stay valid")


class FrameRange(unittest.TestCase):
    def test_frames_range_renumbers_and_rebases(self):
        with tempfile.TemporaryDirectory() as tmp:
            seq = os.path.join(tmp, "002")
            known = build_synthetic(seq)
            out = os.path.join(tmp, "out")
            rc, stdout, stderr = run([f"--sequence={seq}", f"--out={out}", "--cameras=back_camera,left_camera",
                                      "--frames=2:4"])
            self.assertEqual(rc, 0, stderr)
            with open(os.path.join(out, "frames.csv")) as f:
                rows = f.read().splitlines()[1:]
            self.assertEqual([r.split(",")[0] for r in rows], ["0", "1", "2"])
            self.assertAlmostEqual(float(rows[0].split(",")[1]), known["times"][2], delta=1e-6)
            tum = read_tum(os.path.join(out, "groundtruth.tum"))
            np.testing.assert_array_equal([float(x) for x in tum[0][1:]], [0, 0, 0, 0, 0, 0, 1])
            traj = known["traj"]
            T = np.linalg.inv(traj.matrix_at(known["times"][2])) @ traj.matrix_at(known["times"][4])
            np.testing.assert_allclose([float(x) for x in tum[2][1:4]], T[:3, 3], atol=1e-9)
            scan = read_pcd(os.path.join(out, "lidar", "000000.pcd"))
            np.testing.assert_allclose(scan[:, :3], known["points"][2]["p_l"], atol=2e-4, rtol=0)
            self.assertEqual(sorted(os.listdir(os.path.join(out, "cam0"))), ["000000.jpg", "000001.jpg", "000002.jpg"])
            # Calibration comes from all frames, whatever the range.
            rig = read_yaml(os.path.join(out, "rig.yaml"))
            self.assertEqual(rig["cameras"][0]["name"], "back_camera")
            self.assertEqual(rig["cameras"][0]["mask"], "mask_back_camera.png")


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pandaset_test_bad_")
        cls.addClassCleanup(shutil.rmtree, cls.tmp, True)
        cls.pristine = os.path.join(cls.tmp, "pristine")
        build_synthetic(cls.pristine)

    def setUp(self):
        self.case = tempfile.mkdtemp(dir=self.tmp)
        self.seq = os.path.join(self.case, "002")
        shutil.copytree(self.pristine, self.seq)
        self.out = os.path.join(self.case, "out")

    def convert(self, *extra):
        return run([f"--sequence={self.seq}", f"--out={self.out}",
                    "--cameras=front_camera,back_camera,left_camera"] + list(extra))

    def assert_fails_naming(self, path, what=None):
        rc, stdout, stderr = self.convert()
        self.assertEqual(rc, 1, stderr)
        lines = error_lines(stderr)
        self.assertEqual(len(lines), 1, stderr)
        self.assertEqual(stderr.strip().splitlines()[-1], lines[0])  # after any progress lines
        self.assertTrue(lines[0].startswith(f"pandaset_to_pdlvo: error: {path}: "), lines[0])
        if what:
            self.assertIn(what, lines[0])
        self.assertFalse(os.path.exists(self.out))
        self.assertFalse(os.path.exists(self.out + ".partial"))

    def test_missing_camera_folder(self):
        folder = os.path.join(self.seq, "camera", "left_camera")
        shutil.rmtree(folder)
        self.assert_fails_naming(folder, "camera folder does not exist")

    def test_missing_intrinsics(self):
        path = os.path.join(self.seq, "camera", "back_camera", "intrinsics.json")
        os.remove(path)
        self.assert_fails_naming(path, "does not exist")

    def test_camera_timestamps_shorter_than_lidar(self):
        path = os.path.join(self.seq, "camera", "back_camera", "timestamps.json")
        with open(path) as f:
            times = json.load(f)
        with open(path, "w") as f:
            json.dump(times[:-1], f)
        self.assert_fails_naming(path, f"{NUM_FRAMES - 1} timestamps")

    def test_camera_poses_longer_than_lidar(self):
        path = os.path.join(self.seq, "camera", "front_camera", "poses.json")
        with open(path) as f:
            poses = json.load(f)
        with open(path, "w") as f:
            json.dump(poses + poses[-1:], f)
        self.assert_fails_naming(path, f"{NUM_FRAMES + 1} poses")

    def test_lidar_poses_and_timestamps_differ(self):
        path = os.path.join(self.seq, "lidar", "poses.json")
        with open(path) as f:
            poses = json.load(f)
        with open(path, "w") as f:
            json.dump(poses[:-2], f)
        self.assert_fails_naming(path)

    def test_missing_image(self):
        path = os.path.join(self.seq, "camera", "left_camera", "03.jpg")
        os.remove(path)
        self.assert_fails_naming(path, "image does not exist")

    def test_extra_image(self):
        shutil.copyfile(os.path.join(self.seq, "camera", "left_camera", "00.jpg"),
                        os.path.join(self.seq, "camera", "left_camera", f"{NUM_FRAMES:02d}.jpg"))
        self.assert_fails_naming(os.path.join(self.seq, "camera", "left_camera"), f"{NUM_FRAMES + 1} images")

    def test_malformed_json(self):
        path = os.path.join(self.seq, "lidar", "timestamps.json")
        with open(path, "w") as f:
            f.write("[1557539958.5, 1557539958.6,")
        self.assert_fails_naming(path, "malformed JSON")

    def test_corrupt_pickle(self):
        path = os.path.join(self.seq, "lidar", "02.pkl.gz")
        with open(path, "wb") as f:
            f.write(b"this is not a pickle")
        self.assert_fails_naming(path, "cannot read the LiDAR pickle")

    def test_corrupt_pickle_inside_valid_gzip(self):
        path = os.path.join(self.seq, "lidar", "04.pkl.gz")
        with gzip.open(path, "wb") as f:
            f.write(b"\x80\x04garbage")
        self.assert_fails_naming(path, "cannot read the LiDAR pickle")

    def test_pickle_without_time_column(self):
        path = os.path.join(self.seq, "lidar", "01.pkl.gz")
        pd.read_pickle(path).drop(columns=["t"]).to_pickle(path)
        self.assert_fails_naming(path, "no column t")

    def test_corrupt_image(self):
        path = os.path.join(self.seq, "camera", "front_camera", "01.jpg")
        with open(path, "wb") as f:
            f.write(b"GIF89a not a jpeg")
        self.assert_fails_naming(path, "not a JPEG")

    def test_missing_lidar_frame_is_written_without_scan(self):
        path = os.path.join(self.seq, "lidar", "02.pkl.gz")
        os.remove(path)
        rc, stdout, stderr = self.convert()
        self.assertEqual(rc, 0, stderr)
        warnings = [line for line in stderr.splitlines() if "warning" in line]
        self.assertEqual(len(warnings), 1, stderr)
        self.assertIn(path, warnings[0])
        self.assertFalse(os.path.exists(os.path.join(self.out, "lidar", "000002.pcd")))
        for k in (0, 1, 3, 4, 5):
            self.assertTrue(os.path.exists(os.path.join(self.out, "lidar", f"{k:06d}.pcd")))
        for i in range(3):
            self.assertTrue(os.path.exists(os.path.join(self.out, f"cam{i}", "000002.jpg")))
        with open(os.path.join(self.out, "frames.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), NUM_FRAMES + 1)
        self.assertEqual(read_yaml(os.path.join(self.out, "meta.yaml"))["missing_scans"], [2])

    def test_foreign_output_folder_is_not_overwritten(self):
        os.makedirs(self.out)
        keep = os.path.join(self.out, "keep.txt")
        with open(keep, "w") as f:
            f.write("mine")
        rc, stdout, stderr = self.convert()
        self.assertEqual(rc, 1)
        self.assertEqual(len(error_lines(stderr)), 1, stderr)
        self.assertTrue(os.path.exists(keep))

    def test_earlier_output_is_replaced(self):
        rc, _, stderr = self.convert()
        self.assertEqual(rc, 0, stderr)
        stale = os.path.join(self.out, "lidar", "000099.pcd")
        with open(stale, "w") as f:
            f.write("stale")
        rc, _, stderr = self.convert("--frames=0:2")
        self.assertEqual(rc, 0, stderr)
        self.assertFalse(os.path.exists(stale))
        self.assertEqual(len(os.listdir(os.path.join(self.out, "lidar"))), 3)

    def test_bad_flags(self):
        for flags in (["--frames=4:2"], ["--frames=0:99"], ["--frames=abc"], ["--downscale=3"],
                      ["--cameras=front_camera,front_camera"]):
            rc, stdout, stderr = run([f"--sequence={self.seq}", f"--out={self.out}"] + flags)
            self.assertIn(rc, (1, 2), flags)
            self.assertEqual(len(stderr.strip().splitlines()), 1, (flags, stderr))
            self.assertTrue(stderr.startswith("pandaset_to_pdlvo: error: "), (flags, stderr))

    def test_help(self):
        rc, stdout, stderr = run(["--help"])
        self.assertEqual(rc, 0)
        for word in ("--sequence", "--out", "--cameras", "--downscale", "--frames", "time_offset_s", "mask",
                     "T_body_cam", "frames.csv", "groundtruth.tum"):
            self.assertIn(word, stdout)


@unittest.skipUnless(os.path.isdir(REAL), f"the real PandaSet piece is not at {REAL}")
class RealPandaSet(unittest.TestCase):
    """The first 4 frames of the real sequence (the calibration and masks use all its frames)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="pandaset_test_real_")
        cls.addClassCleanup(shutil.rmtree, cls.tmp, True)
        cls.out = os.path.join(cls.tmp, "out")
        rc, stdout, stderr = run([f"--sequence={REAL}", f"--out={cls.out}", "--frames=0:3"])
        if rc != 0:
            raise AssertionError(f"conversion failed ({rc}):\n{stdout}\n{stderr}")
        cls.rig = read_yaml(os.path.join(cls.out, "rig.yaml"))
        cls.meta = read_yaml(os.path.join(cls.out, "meta.yaml"))

    def test_cameras_and_offsets(self):
        names = [c["name"] for c in self.rig["cameras"]]
        self.assertEqual(names, ["front_camera", "front_left_camera", "left_camera", "back_camera", "right_camera",
                                 "front_right_camera"])
        expected_ms = {"right_camera": -18.6, "front_right_camera": -39.1, "front_camera": -49.8,
                       "front_left_camera": -60.6, "left_camera": -81.2, "back_camera": -99.9}
        for cam in self.rig["cameras"]:
            self.assertAlmostEqual(1e3 * cam["time_offset_s"], expected_ms[cam["name"]], delta=0.5, msg=cam["name"])
            self.assertEqual((cam["width"], cam["height"]), (1920, 1080))

    def test_extrinsic_spread_small(self):
        for c in self.meta["calibration"]:
            self.assertLess(c["extrinsic_spread_cm"], 3.0, c["camera"])
            self.assertLess(c["extrinsic_spread_deg"], 0.3, c["camera"])
        back = [c for c in self.meta["calibration"] if c["camera"] == "back_camera"][0]
        self.assertGreater(back["extrinsic_spread_cm_no_interpolation"], 10.0)

    def test_back_camera_mask(self):
        back = [c for c in self.rig["cameras"] if c["name"] == "back_camera"][0]
        mask = cv2.imread(os.path.join(self.out, back["mask"]), cv2.IMREAD_UNCHANGED)
        self.assertEqual(mask.shape, (1080, 1920))
        fraction = float(np.mean(mask == 0))
        self.assertGreater(fraction, 0.05)
        self.assertLess(fraction, 0.40)
        self.assertTrue(np.all(mask[-20:] == 0))  # the car's rear fills the bottom
        self.assertTrue(np.all(mask[:540] == 255))

    def test_four_frames_written(self):
        with open(os.path.join(self.out, "frames.csv")) as f:
            self.assertEqual(len(f.read().splitlines()), 5)
        scans = sorted(os.listdir(os.path.join(self.out, "lidar")))
        self.assertEqual(scans, [f"{k:06d}.pcd" for k in range(4)])
        scan = read_pcd(os.path.join(self.out, "lidar", "000000.pcd"))
        self.assertGreater(len(scan), 100000)
        self.assertGreater(scan[:, 4].min(), -0.11)
        self.assertLess(scan[:, 4].max(), 0.01)


if __name__ == "__main__":
    unittest.main()
