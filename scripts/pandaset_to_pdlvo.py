#!/usr/bin/env python3
"""Converts a PandaSet sequence (the devkit's folder layout) into a pdlvo sequence folder.

Run with --help for what is read, what is written and how the calibration is derived.
"""

import argparse
import json
import math
import os
import re
import shutil
import struct
import sys
import time

PROG = "pandaset_to_pdlvo"
GENERATOR = "pandaset_to_pdlvo 1"

DEFAULT_CAMERAS = ["front_camera", "front_left_camera", "left_camera", "back_camera", "right_camera",
                   "front_right_camera"]

# Mask making (see --help). Intensities are 0..255, gradients are Sobel 3x3 responses of the mean image.
MASK_MIN_SPACING_M = 0.2      # frames used for the mask are at least this far apart (LiDAR positions)
MASK_MIN_FRAMES = 5           # fewer such frames: the car hardly moves, no mask is made
MASK_STATIC_STD = 2.5         # a pixel whose temporal std is below this is "static"
MASK_EDGE_CAP = 100.0         # edge reward of the outline search saturates here
MASK_EDGE_NONE = 30.0         # reward of "no outline in this column" (an edge weaker than this is none)
MASK_ENTER_COST = 200.0       # cost of starting or ending an outline stretch
MASK_MAX_SLOPE = 2            # the outline moves at most this many rows from one column to the next
MASK_SLOPE_COST = 2.0         # cost per row of such a move
MASK_MIN_STATIC = 0.5         # a mask is kept only if at least this fraction of it is static
MASK_MIN_FRACTION = 0.01      # and if it covers at least this fraction of the image
MASK_DILATION = 0.008         # safety margin around the mask, as a fraction of the output image height

# Warnings about the calibration derived from the poses.
WARN_SPREAD_CM = 5.0
WARN_SPREAD_DEG = 0.5
WARN_OFFSET_SPREAD_MS = 10.0

HELP_DESCRIPTION = """\
Converts one PandaSet sequence folder (the devkit's layout: camera/<name>/NN.jpg, intrinsics.json, poses.json,
timestamps.json; lidar/NN.pkl.gz, poses.json, timestamps.json) into a pdlvo sequence folder that pdlvo_run and
the other pdlvo tools read.
"""

HELP_EPILOG = """\
what is written into --out:
  rig.yaml         one entry per camera (in --cameras order, camera 0 first): name, width, height, fx, fy,
                   cx, cy, T_body_cam (4x4 row-major), time_offset_s and, where one was made, mask; lidar:
                   T_body_lidar = identity. The body frame is the LiDAR frame (the frame of lidar/poses.json).
  frames.csv       index,timestamp: index 0..N-1 over the converted frames, timestamp = the frame's LiDAR time
                   in Unix seconds (%.6f, as PandaSet gives it; pdlvo keeps timestamps in double precision,
                   which resolves Unix seconds to better than a microsecond, so nothing is subtracted).
  groundtruth.tum  T_w_body per frame: the LiDAR pose relative to the first converted frame's LiDAR pose
                   (T_w0^-1 T_wk), TUM lines "t tx ty tz qx qy qz qw", t as in frames.csv.
  cam<i>/<index:06d>.jpg
                   camera i's image of the frame. --downscale=1: the original JPEG bytes, unchanged (pdlvo
                   decodes to grayscale). --downscale=2: decoded to grayscale, each output pixel the mean of
                   a 2x2 input block (pixel centres: output (u,v) = mean of input 2u..2u+1, 2v..2v+1), width
                   and height halved (integer division), JPEG quality 95; intrinsics fx/2, fy/2,
                   cx' = (cx + 0.5)/2 - 0.5, cy' likewise.
  lidar/<index:06d>.pcd
                   binary PCD, float32 fields x y z intensity t: the Pandar64 points (rows with d == 0 when
                   there is a d column) as the spinning sensor measured them: each point in the LiDAR frame
                   at its own time, p = T_world_lidar(t_point)^-1 p_world, and t = t_point - frame timestamp
                   (seconds). A frame whose lidar/NN.pkl.gz is missing is written without a scan (a warning).
  mask_<camera>.png
                   8-bit, 255 = valid, 0 = masked (the ego vehicle), at the output resolution; only for
                   cameras that see a part of the ego vehicle (named by that camera's rig.yaml entry).
  meta.yaml        what made the folder (source, cameras, downscale, frame range) and the calibration
                   statistics printed in the summary. Not read by pdlvo.
  The folder is built as <out>.partial and renamed to --out when complete. An existing --out is replaced
  only if it is empty or an earlier output of this converter.

how the calibration is derived (always from all frames of the sequence, whatever --frames says):
  LiDAR pose at any time t: interpolated between the two LiDAR poses around t (position linearly, rotation
  along the geodesic, i.e. slerp), extrapolated from the first or last two poses outside their times.
  time_offset_s    mean over frames of (camera timestamp - LiDAR timestamp): the camera's image is taken at
                   frame time + time_offset_s (negative: before the LiDAR time). Its spread is printed.
  T_body_cam       mean over frames of T_world_lidar(t_cam_k)^-1 T_world_cam_k with the LiDAR pose at the
                   camera's capture time t_cam_k (translation averaged, rotation the projection of the mean
                   rotation matrix onto SO(3)). The spread (largest deviation from the mean, cm and degrees)
                   is printed with this interpolation and, for comparison, without it (with the LiDAR pose
                   of the same frame).
  ego-vehicle mask From the frames at least 0.2 m apart (LiDAR positions; at least 5 of them, else no masks):
                   the temporal mean and standard deviation per pixel of the grayscale images (decoded at
                   reduced size). The ego vehicle's outline is a sharp edge of the mean image (it moves with
                   the rig, the scene blurs out); a dynamic-programming search finds it across the columns of
                   the lower half of the image, the mask is everything below it. It is kept only if most of it
                   is static (low temporal std) and it covers at least 1% of the image, then dilated by
                   0.8% of the image height. Check it: it is written as mask_<camera>.png.

errors:
  Bad input (a missing camera folder, intrinsics file or image, poses, timestamps or images of different
  lengths, a corrupt JSON file, pickle or image) prints one line "pandaset_to_pdlvo: error: <file>: <what>"
  and exits with 1; nothing is left in --out. So do --frames or --cameras that do not fit the data;
  malformed flags exit with 2. Exit 0 only on success.
  The LiDAR files are Python pickles (the devkit's format): convert only data you trust.

needs:
  Python 3 with numpy, pandas and OpenCV (Debian: python3-numpy python3-pandas python3-opencv, which
  scripts/install_deps.sh installs). If the python3 that runs this script lacks them and /usr/bin/python3 is
  another interpreter, the script runs itself again with /usr/bin/python3.

example:
  scripts/pandaset_to_pdlvo.py --sequence=../shared/data/pandaset_002 --out=/tmp/pandaset_002 --downscale=2
"""


# ----------------------------------------------------------------------------------------------------------
# Errors and messages


class InputError(Exception):
    """Bad input: names the file and what is wrong with it."""

    def __init__(self, path, what):
        super().__init__(f"{path}: {what}")


def warn(message):
    sys.stderr.write(f"{PROG}: warning: {message}\n")
    sys.stderr.flush()


def progress(message):
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


def import_modules():
    """Imports numpy, pandas and cv2 into the module's globals, or runs the script again with the system
    Python 3 when the current interpreter lacks them."""
    global np, pd, cv2
    try:
        import numpy as np  # noqa: F401
        import pandas as pd  # noqa: F401
        import cv2  # noqa: F401
    except ImportError as e:
        system = "/usr/bin/python3"
        if (os.environ.get("PANDASET_TO_PDLVO_REEXEC") != "1" and os.path.exists(system)
                and os.path.realpath(sys.executable) != os.path.realpath(system)):
            os.environ["PANDASET_TO_PDLVO_REEXEC"] = "1"
            sys.stdout.flush()
            sys.stderr.flush()
            os.execv(system, [system, os.path.abspath(__file__)] + sys.argv[1:])
        raise InputError(sys.executable, f"Python module '{e.name}' is missing (Debian: apt-get install "
                                         "python3-numpy python3-pandas python3-opencv)")


# ----------------------------------------------------------------------------------------------------------
# Rotations (numpy, vectorised over leading dimensions). Quaternions are [w, x, y, z].


def quat_to_rot(q):
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def rot_to_quat(R):
    """Unit quaternions [w, x, y, z] with w >= 0 (Shepperd's method: the largest of the four is found from
    the diagonal, the others from the off-diagonal terms)."""
    R = np.asarray(R, dtype=float)
    shape = R.shape[:-2]
    R = R.reshape(-1, 3, 3)
    tr = np.trace(R, axis1=1, axis2=2)
    d = np.stack([tr, R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], axis=1)
    pick = np.argmax(d, axis=1)
    q = np.empty((R.shape[0], 4))
    for case in range(4):
        s = pick == case
        if not np.any(s):
            continue
        m = R[s]
        if case == 0:
            r = np.sqrt(1.0 + tr[s]) * 2.0
            q[s] = np.stack([0.25 * r, (m[:, 2, 1] - m[:, 1, 2]) / r, (m[:, 0, 2] - m[:, 2, 0]) / r,
                             (m[:, 1, 0] - m[:, 0, 1]) / r], axis=1)
        elif case == 1:
            r = np.sqrt(1.0 + m[:, 0, 0] - m[:, 1, 1] - m[:, 2, 2]) * 2.0
            q[s] = np.stack([(m[:, 2, 1] - m[:, 1, 2]) / r, 0.25 * r, (m[:, 0, 1] + m[:, 1, 0]) / r,
                             (m[:, 0, 2] + m[:, 2, 0]) / r], axis=1)
        elif case == 2:
            r = np.sqrt(1.0 - m[:, 0, 0] + m[:, 1, 1] - m[:, 2, 2]) * 2.0
            q[s] = np.stack([(m[:, 0, 2] - m[:, 2, 0]) / r, (m[:, 0, 1] + m[:, 1, 0]) / r, 0.25 * r,
                             (m[:, 1, 2] + m[:, 2, 1]) / r], axis=1)
        else:
            r = np.sqrt(1.0 - m[:, 0, 0] - m[:, 1, 1] + m[:, 2, 2]) * 2.0
            q[s] = np.stack([(m[:, 1, 0] - m[:, 0, 1]) / r, (m[:, 0, 2] + m[:, 2, 0]) / r,
                             (m[:, 1, 2] + m[:, 2, 1]) / r, 0.25 * r], axis=1)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1.0
    return q.reshape(shape + (4,))


def rot_log(R):
    """Rotation vectors (axis * angle) of rotation matrices, robust for every angle (through the quaternion)."""
    q = rot_to_quat(R)
    v = q[..., 1:]
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    w = q[..., :1]
    safe_n = np.where(n > 1e-12, n, 1.0)
    scale = np.where(n > 1e-12, 2.0 * np.arctan2(n, w) / safe_n, 2.0 / w)
    return v * scale


def rot_exp(w):
    """Rotation matrices of rotation vectors (Rodrigues, with series near zero)."""
    w = np.asarray(w, dtype=float)
    theta2 = np.sum(w * w, axis=-1)
    theta = np.sqrt(theta2)
    small = theta < 1e-6
    safe = np.where(small, 1.0, theta)
    a = np.where(small, 1.0 - theta2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - theta2 / 24.0, (1.0 - np.cos(safe)) / (safe * safe))
    W = np.zeros(w.shape[:-1] + (3, 3))
    W[..., 0, 1], W[..., 0, 2] = -w[..., 2], w[..., 1]
    W[..., 1, 0], W[..., 1, 2] = w[..., 2], -w[..., 0]
    W[..., 2, 0], W[..., 2, 1] = -w[..., 1], w[..., 0]
    return np.eye(3) + a[..., None, None] * W + b[..., None, None] * (W @ W)


def rot_angle(R):
    """Rotation angles (radians) of rotation matrices, accurate also for tiny angles."""
    return np.linalg.norm(rot_log(R), axis=-1)


def mean_rotation(Rs):
    """The rotation nearest (Frobenius) to the mean of the matrices: the SVD projection onto SO(3)."""
    U, _, Vt = np.linalg.svd(np.mean(Rs, axis=0))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


class PoseTrack:
    """Poses at increasing times; pose_at() interpolates (position linearly, rotation along the geodesic
    between neighbouring poses) and extrapolates from the two nearest poses outside the time span."""

    def __init__(self, times, R, p):
        self.times = np.asarray(times, dtype=float)
        self.R = R
        self.p = p
        self.rel = rot_log(np.swapaxes(R[:-1], 1, 2) @ R[1:])  # rotation of each segment, in the earlier pose

    def pose_at(self, t):
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        a = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
        p = self.p[i] + a[..., None] * (self.p[i + 1] - self.p[i])
        R = self.R[i] @ rot_exp(a[..., None] * self.rel[i])
        return R, p


# ----------------------------------------------------------------------------------------------------------
# Reading PandaSet


def read_json(path, what):
    if not os.path.exists(path):
        raise InputError(path, f"{what} does not exist")
    try:
        with open(path, "rb") as f:
            return json.loads(f.read().decode("utf-8"))
    except (ValueError, UnicodeDecodeError) as e:
        raise InputError(path, f"malformed JSON ({e})")
    except OSError as e:
        raise InputError(path, f"cannot read {what} ({e.strerror})")


def finite_number(value, path, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError(path, f"{where}: expected a finite number, got {json.dumps(value)[:40]}")
    return float(value)


def read_timestamps(path, increasing):
    data = read_json(path, "timestamps file")
    if not isinstance(data, list) or not data:
        raise InputError(path, "expected a non-empty list of timestamps")
    t = np.array([finite_number(v, path, f"entry {k}") for k, v in enumerate(data)])
    if increasing:
        bad = np.nonzero(np.diff(t) <= 0)[0]
        if bad.size:
            raise InputError(path, f"entry {bad[0] + 1}: timestamps do not increase")
    return t


def read_poses(path):
    data = read_json(path, "poses file")
    if not isinstance(data, list) or not data:
        raise InputError(path, "expected a non-empty list of poses")
    positions, headings = [], []
    for k, entry in enumerate(data):
        try:
            pos, head = entry["position"], entry["heading"]
            p = [finite_number(pos[a], path, f"entry {k}: position {a}") for a in "xyz"]
            q = [finite_number(head[a], path, f"entry {k}: heading {a}") for a in "wxyz"]
        except (KeyError, TypeError):
            raise InputError(path, f"entry {k}: expected {{position: {{x, y, z}}, heading: {{w, x, y, z}}}}")
        norm = math.sqrt(sum(c * c for c in q))
        if abs(norm - 1.0) > 1e-3:
            raise InputError(path, f"entry {k}: heading is not a unit quaternion (norm {norm:.6g})")
        positions.append(p)
        headings.append(q)
    return quat_to_rot(np.array(headings)), np.array(positions)


def read_intrinsics(path):
    data = read_json(path, "intrinsics file")
    if not isinstance(data, dict):
        raise InputError(path, "expected {fx, fy, cx, cy}")
    values = {}
    for key in ("fx", "fy", "cx", "cy"):
        if key not in data:
            raise InputError(path, f"no '{key}'")
        values[key] = finite_number(data[key], path, key)
    if values["fx"] <= 0 or values["fy"] <= 0:
        raise InputError(path, "fx and fy must be positive")
    return values


def jpeg_size(path):
    """(width, height) from a JPEG's frame header, without decoding the image."""
    try:
        with open(path, "rb") as f:
            data = f.read(1 << 20)
    except OSError as e:
        raise InputError(path, f"cannot read image ({e.strerror})")
    if data[:2] != b"\xff\xd8":
        raise InputError(path, "not a JPEG image")
    i = 2
    while i + 4 <= len(data):
        if data[i] != 0xFF:
            raise InputError(path, "corrupt JPEG image (bad marker)")
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte
            i += 1
            continue
        if marker in (0x01,) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        (length,) = struct.unpack(">H", data[i + 2:i + 4])
        if 0xC0 <= marker <= 0xCF and marker not in (0xC4, 0xC8, 0xCC):
            if i + 9 > len(data):
                break
            height, width = struct.unpack(">HH", data[i + 5:i + 9])
            if width == 0 or height == 0:
                raise InputError(path, "JPEG image without a size")
            return width, height
        if marker == 0xDA:  # image data before any frame header
            break
        i += 2 + length
    raise InputError(path, "corrupt JPEG image (no frame header)")


class Camera:
    """One PandaSet camera: intrinsics, per-frame poses and timestamps, image files and size."""

    def __init__(self, folder, name, num_frames):
        self.name = name
        self.folder = os.path.join(folder, "camera", name)
        if not os.path.isdir(self.folder):
            raise InputError(self.folder, "camera folder does not exist")
        self.intrinsics = read_intrinsics(os.path.join(self.folder, "intrinsics.json"))
        poses_path = os.path.join(self.folder, "poses.json")
        times_path = os.path.join(self.folder, "timestamps.json")
        self.R, self.p = read_poses(poses_path)
        self.times = read_timestamps(times_path, increasing=True)
        if len(self.p) != num_frames:
            raise InputError(poses_path, f"{len(self.p)} poses, but lidar/timestamps.json has {num_frames} frames")
        if len(self.times) != num_frames:
            raise InputError(times_path, f"{len(self.times)} timestamps, but lidar/timestamps.json has "
                                         f"{num_frames} frames")
        images = sorted(f for f in os.listdir(self.folder) if re.fullmatch(r"\d+\.jpg", f))
        self.images = [os.path.join(self.folder, f"{k:02d}.jpg") for k in range(num_frames)]
        for path in self.images:
            if not os.path.isfile(path):
                raise InputError(path, f"image does not exist (poses.json has {num_frames} frames)")
        if len(images) != num_frames:
            raise InputError(self.folder, f"{len(images)} images, but lidar/timestamps.json has {num_frames} frames")
        self.width, self.height = jpeg_size(self.images[0])
        self.first_image = self.images[0]

    def check_size(self, path):
        size = jpeg_size(path)
        if size != (self.width, self.height):
            raise InputError(path, f"image is {size[0]}x{size[1]}, {self.first_image} is {self.width}x{self.height}")


def read_scan(path):
    """The points of one LiDAR pickle: (xyz world [n,3], intensity [n], time [n]) as float64, the d == 0
    rows only, non-finite rows dropped; also the number of rows dropped for being non-finite."""
    try:
        df = pd.read_pickle(path)
    except Exception as e:  # pickles fail in many ways; any of them means a corrupt file
        raise InputError(path, f"cannot read the LiDAR pickle ({type(e).__name__}: {str(e)[:100]})")
    if not isinstance(df, pd.DataFrame):
        raise InputError(path, f"expected a pandas DataFrame, found {type(df).__name__}")
    missing = [c for c in ("x", "y", "z", "i", "t") if c not in df.columns]
    if missing:
        raise InputError(path, f"no column {', '.join(missing)} (columns: {', '.join(map(str, df.columns))})")
    if "d" in df.columns:
        df = df[df["d"].to_numpy() == 0]
    try:
        xyz = df[["x", "y", "z"]].to_numpy(dtype=np.float64)
        intensity = df["i"].to_numpy(dtype=np.float64)
        t = df["t"].to_numpy(dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InputError(path, f"non-numeric point data ({e})")
    ok = np.isfinite(xyz).all(axis=1) & np.isfinite(intensity) & np.isfinite(t)
    return xyz[ok], intensity[ok], t[ok], int(np.count_nonzero(~ok))


# ----------------------------------------------------------------------------------------------------------
# Writing pdlvo files


def pcd_header(points):
    """The header pdlvo writes for a binary scan with per-point time (lidar_scan_io.cc)."""
    n = str(points)
    return ("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
            "FIELDS x y z intensity t\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
            f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA binary\n")


def write_pcd(path, xyz, intensity, t):
    data = np.empty((len(xyz), 5), dtype="<f4")
    data[:, :3] = xyz
    data[:, 3] = intensity
    data[:, 4] = t
    with open(path, "wb") as f:
        f.write(pcd_header(len(xyz)).encode("ascii"))
        f.write(data.tobytes())


def yaml_number(x):
    return repr(float(x))


def row_major(R, p):
    M = np.eye(4)
    M[:3, :3] = R
    M[:3, 3] = p
    return "[" + ", ".join(yaml_number(v) for v in M.reshape(-1)) + "]"


def write_rig_yaml(path, cameras, description):
    lines = [f"description: {json.dumps(description)}", "cameras:"]
    for cam in cameras:
        K = cam["intrinsics"]
        lines += [f"  - name: {json.dumps(cam['name'])}",
                  f"    width: {cam['width']}",
                  f"    height: {cam['height']}",
                  f"    fx: {yaml_number(K['fx'])}",
                  f"    fy: {yaml_number(K['fy'])}",
                  f"    cx: {yaml_number(K['cx'])}",
                  f"    cy: {yaml_number(K['cy'])}",
                  f"    T_body_cam: {row_major(cam['R_body_cam'], cam['p_body_cam'])}",
                  f"    time_offset_s: {yaml_number(cam['time_offset_s'])}"]
        if cam.get("mask"):
            lines.append(f"    mask: {json.dumps(cam['mask'])}")
    lines += ["lidar:", f"  T_body_lidar: {row_major(np.eye(3), np.zeros(3))}"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def downscale_gray(path):
    image = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise InputError(path, "cannot decode image")
    h, w = image.shape[0] // 2, image.shape[1] // 2
    blocks = image[:2 * h, :2 * w].reshape(h, 2, w, 2).astype(np.uint16).sum(axis=(1, 3))
    return ((blocks + 2) // 4).astype(np.uint8)  # the 2x2 mean, rounded


# ----------------------------------------------------------------------------------------------------------
# Calibration from the poses


def extrinsic_stats(R_lc, p_lc):
    """Mean of per-frame extrinsics and their largest deviation from it (cm, degrees)."""
    R = mean_rotation(R_lc)
    p = p_lc.mean(axis=0)
    dt = np.linalg.norm(p_lc - p, axis=1).max() * 100.0
    dr = np.degrees(rot_angle(R.T[None] @ R_lc).max())
    return R, p, dt, dr


def calibrate_camera(cam, lidar_track, lidar_R, lidar_p, lidar_times):
    """T_body_cam and time offset of a camera from its poses and the LiDAR poses, with statistics."""
    R_wl, p_wl = lidar_track.pose_at(cam.times)
    R_lw = np.swapaxes(R_wl, 1, 2)
    R_lc = R_lw @ cam.R
    p_lc = np.einsum("kij,kj->ki", R_lw, cam.p - p_wl)
    R, p, dt, dr = extrinsic_stats(R_lc, p_lc)
    # The same without moving the LiDAR pose to the camera's time, for comparison.
    R_lw0 = np.swapaxes(lidar_R, 1, 2)
    _, _, dt0, dr0 = extrinsic_stats(R_lw0 @ cam.R, np.einsum("kij,kj->ki", R_lw0, cam.p - lidar_p))
    offsets = cam.times - lidar_times
    return {"R": R, "p": p, "spread_cm": dt, "spread_deg": dr, "spread_cm_no_interp": dt0,
            "spread_deg_no_interp": dr0, "time_offset_s": float(offsets.mean()),
            "offset_spread_ms": float((offsets.max() - offsets.min()) * 1e3)}


# ----------------------------------------------------------------------------------------------------------
# The ego-vehicle mask


def mask_frames(positions):
    """Frames at least MASK_MIN_SPACING_M apart, greedily from the first."""
    chosen = [0]
    for k in range(1, len(positions)):
        if np.linalg.norm(positions[k] - positions[chosen[-1]]) >= MASK_MIN_SPACING_M:
            chosen.append(k)
    return chosen


def reduce_flag(width):
    """The OpenCV reduced-decoding flag that keeps the image at least 320 pixels wide, and its factor."""
    for factor, flag in ((8, cv2.IMREAD_REDUCED_GRAYSCALE_8), (4, cv2.IMREAD_REDUCED_GRAYSCALE_4),
                         (2, cv2.IMREAD_REDUCED_GRAYSCALE_2)):
        if width // factor >= 320:
            return flag, factor
    return cv2.IMREAD_GRAYSCALE, 1


def find_outline(E):
    """Rows of the ego vehicle's outline per column of the band E (edge strength, rows x columns), or
    E.shape[0] where a column has none. Dynamic programming over the columns: the path gains the (capped)
    edge strength of the rows it passes, or MASK_EDGE_NONE in a column without outline; it moves at most
    MASK_MAX_SLOPE rows per column and pays MASK_ENTER_COST to switch between outline and none."""
    rows, cols = E.shape
    S = np.minimum(E, MASK_EDGE_CAP)
    none = rows
    NEG = -1e18
    acc = np.concatenate([S[:, 0], [MASK_EDGE_NONE]])
    back = np.zeros((cols, rows + 1), dtype=np.int32)
    index = np.arange(rows)
    for u in range(1, cols):
        best = acc[none] - MASK_ENTER_COST + np.zeros(rows)
        arg = np.full(rows, none, dtype=np.int32)
        for d in range(-MASK_MAX_SLOPE, MASK_MAX_SLOPE + 1):
            src = index + d
            valid = (src >= 0) & (src < rows)
            cand = np.full(rows, NEG)
            cand[valid] = acc[src[valid]] - MASK_SLOPE_COST * abs(d)
            better = cand > best
            best[better] = cand[better]
            arg[better] = src[better]
        leave = int(np.argmax(acc[:rows]))
        stay_none = acc[none]
        to_none, from_state = (stay_none, none) if stay_none >= acc[leave] - MASK_ENTER_COST else \
            (acc[leave] - MASK_ENTER_COST, leave)
        back[u, :rows] = arg
        back[u, none] = from_state
        acc = np.concatenate([best + S[:, u], [to_none + MASK_EDGE_NONE]])
    state = int(np.argmax(acc))
    outline = np.empty(cols, dtype=np.int64)
    for u in range(cols - 1, -1, -1):
        outline[u] = state
        state = back[u, state]
    return outline


def make_mask(cam, frames, out_width, out_height):
    """The ego-vehicle mask of a camera at the output size (uint8, 255 valid, 0 masked) and statistics,
    or (None, statistics) when the camera does not see the ego vehicle."""
    flag, factor = reduce_flag(cam.width)
    images = []
    for k in frames:
        image = cv2.imread(cam.images[k], flag)
        if image is None:
            raise InputError(cam.images[k], "cannot decode image")
        images.append(image.astype(np.float32))
    stack = np.stack(images)
    std = stack.std(axis=0)
    mean = stack.mean(axis=0)
    edges = np.hypot(cv2.Sobel(mean, cv2.CV_32F, 1, 0), cv2.Sobel(mean, cv2.CV_32F, 0, 1))
    h, w = mean.shape
    top = h // 2  # the ego vehicle is searched in the lower half
    outline = find_outline(edges[top:]) + top
    low = (np.arange(h)[:, None] >= outline[None, :]).astype(np.uint8)
    area = float(low.mean())
    static = float((std[low > 0] < MASK_STATIC_STD).mean()) if area > 0 else 0.0
    stats = {"static_fraction": static, "fraction": 0.0}
    if area < MASK_MIN_FRACTION or static < MASK_MIN_STATIC:
        stats["reason"] = (f"no ego vehicle found (outline area {100 * area:.1f}%, of it static "
                           f"{100 * static:.0f}%)")
        return None, stats
    masked = cv2.resize(low, (out_width, out_height), interpolation=cv2.INTER_NEAREST)
    radius = max(1, int(round(MASK_DILATION * out_height)))
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1))
    masked = cv2.dilate(masked, kernel)
    stats["fraction"] = float(masked.mean())
    stats["reduced_by"] = factor
    return np.where(masked > 0, 0, 255).astype(np.uint8), stats


# ----------------------------------------------------------------------------------------------------------
# The conversion


def parse_frames(text, num_frames):
    m = re.fullmatch(r"\s*(\d*)\s*:\s*(\d*)\s*", text or ":")
    if not m:
        raise InputError("--frames", f"expected FIRST:LAST, got '{text}'")
    first = int(m.group(1)) if m.group(1) else 0
    last = int(m.group(2)) if m.group(2) else num_frames - 1
    if not 0 <= first <= last < num_frames:
        raise InputError("--frames", f"{first}:{last} is not within the sequence's frames 0:{num_frames - 1}")
    return list(range(first, last + 1))


def check_out_folder(out):
    """The output folder may be absent, empty or an earlier output of this converter."""
    if not os.path.exists(out):
        return
    if not os.path.isdir(out):
        raise InputError(out, "--out exists and is not a folder")
    if not os.listdir(out):
        return
    meta = os.path.join(out, "meta.yaml")
    try:
        with open(meta) as f:
            first = f.readline()
        ours = first.startswith("generator:") and PROG in first
    except (OSError, ValueError):
        ours = False
    if not ours:
        raise InputError(out, "--out exists, is not empty and is not an output of pandaset_to_pdlvo "
                              "(not overwritten; remove it or choose another folder)")


def folder_bytes(folder):
    total = 0
    for root, _, files in os.walk(folder):
        for f in files:
            total += os.path.getsize(os.path.join(root, f))
    return total


def convert(args):
    start = time.monotonic()
    seq = os.path.abspath(args.sequence)
    out = os.path.abspath(args.out)
    if not os.path.isdir(seq):
        raise InputError(seq, "sequence folder does not exist")
    names = [c.strip() for c in args.cameras.split(",")] if args.cameras else list(DEFAULT_CAMERAS)
    if not names or any(not n for n in names):
        raise InputError("--cameras", f"empty camera name in '{args.cameras}'")
    for n in names:
        if names.count(n) > 1:
            raise InputError("--cameras", f"camera '{n}' is listed twice")
        if os.sep in n or n in (".", ".."):
            raise InputError("--cameras", f"'{n}' is not a camera name")
    check_out_folder(out)

    # --- Input: LiDAR poses and cameras (all frames of the sequence).
    lidar_times = read_timestamps(os.path.join(seq, "lidar", "timestamps.json"), increasing=True)
    num = len(lidar_times)
    poses_path = os.path.join(seq, "lidar", "poses.json")
    lidar_R, lidar_p = read_poses(poses_path)
    if len(lidar_p) != num:
        raise InputError(poses_path, f"{len(lidar_p)} poses, but lidar/timestamps.json has {num}")
    if num < 2:
        raise InputError(poses_path, "at least 2 frames are needed (the LiDAR poses are interpolated)")
    lidar_track = PoseTrack(lidar_times, lidar_R, lidar_p)
    frames = parse_frames(args.frames, num)
    cameras = [Camera(seq, n, num) for n in names]
    for cam in cameras:
        for k in frames:
            cam.check_size(cam.images[k])
    progress(f"{seq}: {num} frames, cameras {', '.join(names)}; converting frames {frames[0]}..{frames[-1]} "
             f"({len(frames)}) at downscale {args.downscale}")

    # --- Calibration and masks.
    chosen = mask_frames(lidar_p)
    if len(chosen) < MASK_MIN_FRAMES:
        warn(f"the LiDAR moves only through {len(chosen)} positions {MASK_MIN_SPACING_M} m apart "
             f"(at least {MASK_MIN_FRAMES} are needed): no ego-vehicle masks are made")
    rig_cameras, calib = [], []
    for i, cam in enumerate(cameras):
        c = calibrate_camera(cam, lidar_track, lidar_R, lidar_p, lidar_times)
        if c["spread_cm"] > WARN_SPREAD_CM or c["spread_deg"] > WARN_SPREAD_DEG:
            warn(f"{cam.name}: the camera-to-LiDAR extrinsic varies by {c['spread_cm']:.1f} cm, "
                 f"{c['spread_deg']:.2f} deg over the frames (poses inconsistent?)")
        if c["offset_spread_ms"] > WARN_OFFSET_SPREAD_MS:
            warn(f"{cam.name}: the time offset to the LiDAR varies by {c['offset_spread_ms']:.1f} ms")
        ds = args.downscale
        K = dict(cam.intrinsics)
        if ds == 2:
            K = {"fx": K["fx"] / 2, "fy": K["fy"] / 2, "cx": (K["cx"] + 0.5) / 2 - 0.5,
                 "cy": (K["cy"] + 0.5) / 2 - 0.5}
        width, height = cam.width // ds, cam.height // ds
        mask, mask_stats = (None, {"fraction": 0.0, "static_fraction": 0.0, "reason": "too little motion"})
        if len(chosen) >= MASK_MIN_FRAMES:
            mask, mask_stats = make_mask(cam, chosen, width, height)
        c["mask"] = mask
        c["mask_stats"] = mask_stats
        calib.append(c)
        rig_cameras.append({"name": cam.name, "width": width, "height": height, "intrinsics": K,
                            "R_body_cam": c["R"], "p_body_cam": c["p"], "time_offset_s": c["time_offset_s"],
                            "mask": f"mask_{cam.name}.png" if mask is not None else None})
        masked = (f"mask {100 * mask_stats['fraction']:.1f}%" if mask is not None
                  else f"no mask: {mask_stats['reason']}")
        progress(f"camera {i} {cam.name}: offset {1e3 * c['time_offset_s']:+.1f} ms (spread "
                 f"{c['offset_spread_ms']:.2f} ms), extrinsic spread {c['spread_cm']:.2f} cm "
                 f"{c['spread_deg']:.3f} deg (without interpolation {c['spread_cm_no_interp']:.1f} cm "
                 f"{c['spread_deg_no_interp']:.3f} deg), {masked}")

    # --- Output, built aside and renamed when complete.
    partial = out + ".partial"
    if os.path.exists(partial):
        shutil.rmtree(partial)
    os.makedirs(partial)
    try:
        summary = write_output(args, seq, partial, cameras, rig_cameras, calib, frames, lidar_times,
                               lidar_R, lidar_p, lidar_track)
        if os.path.exists(out):
            shutil.rmtree(out)
        os.rename(partial, out)
    except BaseException:
        shutil.rmtree(partial, ignore_errors=True)
        raise

    # --- Summary.
    elapsed = time.monotonic() - start
    print(f"{PROG}: wrote {out} ({folder_bytes(out) / 1e6:.1f} MB) in {elapsed:.1f} s")
    print(f"  frames: {len(frames)} (source {frames[0]}..{frames[-1]}), scans: {summary['scans']} "
          f"({summary['points']} points), missing scans: {summary['missing'] or 'none'}")
    print(f"  {'camera':<20} {'size':>9} {'offset ms':>10} {'spread cm/deg':>15} {'no interp cm/deg':>17} "
          f"{'mask':>6}")
    for cam, r, c in zip(cameras, rig_cameras, calib):
        mask = f"{100 * c['mask_stats']['fraction']:.1f}%" if c["mask"] is not None else "-"
        print(f"  {cam.name:<20} {r['width']:>4}x{r['height']:<4} {1e3 * c['time_offset_s']:>+10.2f} "
              f"{c['spread_cm']:>8.2f}/{c['spread_deg']:.3f} {c['spread_cm_no_interp']:>10.1f}/"
              f"{c['spread_deg_no_interp']:.3f} {mask:>6}")
    return 0


def write_output(args, seq, folder, cameras, rig_cameras, calib, frames, lidar_times, lidar_R, lidar_p,
                 lidar_track):
    for i in range(len(cameras)):
        os.makedirs(os.path.join(folder, f"cam{i}"))
    os.makedirs(os.path.join(folder, "lidar"))
    for r, c in zip(rig_cameras, calib):
        if c["mask"] is not None:
            path = os.path.join(folder, r["mask"])
            if not cv2.imwrite(path, c["mask"]):
                raise InputError(path, "cannot write mask")
    write_rig_yaml(os.path.join(folder, "rig.yaml"), rig_cameras,
                   f"PandaSet {os.path.basename(seq)} converted by {PROG}; body = LiDAR frame")

    # Frames, ground truth and images.
    k0 = frames[0]
    R0T, p0 = lidar_R[k0].T, lidar_p[k0]
    quats = rot_to_quat(R0T[None] @ lidar_R[frames])
    with open(os.path.join(folder, "frames.csv"), "w") as fc, \
            open(os.path.join(folder, "groundtruth.tum"), "w") as fg:
        fc.write("index,timestamp\n")
        fg.write("# timestamp tx ty tz qx qy qz qw\n")
        for index, k in enumerate(frames):
            p = R0T @ (lidar_p[k] - p0)
            w, x, y, z = quats[index]
            fc.write(f"{index},{lidar_times[k]:.6f}\n")
            fg.write(f"{lidar_times[k]:.6f} {p[0]:.17g} {p[1]:.17g} {p[2]:.17g} {x:.17g} {y:.17g} {z:.17g} "
                     f"{w:.17g}\n")

    points_total, scans, missing = 0, 0, []
    for index, k in enumerate(frames):
        for i, cam in enumerate(cameras):
            target = os.path.join(folder, f"cam{i}", f"{index:06d}.jpg")
            if args.downscale == 1:
                shutil.copyfile(cam.images[k], target)
            elif not cv2.imwrite(target, downscale_gray(cam.images[k]), [cv2.IMWRITE_JPEG_QUALITY, 95]):
                raise InputError(target, "cannot write image")
        source = os.path.join(seq, "lidar", f"{k:02d}.pkl.gz")
        line = f"frame {index + 1}/{len(frames)} (source {k:02d}): "
        if not os.path.exists(source):
            warn(f"{source}: LiDAR frame missing: frame {index} is written without a scan")
            missing.append(index)
            progress(line + "images, no scan")
            continue
        xyz_w, intensity, t, dropped = read_scan(source)
        # Each point in the LiDAR frame at its own time.
        R_wl, p_wl = lidar_track.pose_at(t)
        xyz_l = np.einsum("nji,nj->ni", R_wl, xyz_w - p_wl)
        rel = t - lidar_times[k]
        write_pcd(os.path.join(folder, "lidar", f"{index:06d}.pcd"), xyz_l, intensity, rel)
        points_total += len(t)
        scans += 1
        times = f"t {rel.min():+.4f}..{rel.max():+.4f} s" if len(t) else "no points"
        progress(line + f"{len(t)} points, {times}" + (f", {dropped} non-finite dropped" if dropped else ""))
        if len(t) == 0:
            warn(f"{source}: no points")

    with open(os.path.join(folder, "meta.yaml"), "w") as f:
        f.write(f"generator: {json.dumps(GENERATOR)}\n")
        f.write(f"source: {json.dumps(seq)}\n")
        f.write(f"cameras: {json.dumps([c.name for c in cameras])}\n")
        f.write(f"downscale: {args.downscale}\n")
        f.write(f"source_frames: [{frames[0]}, {frames[-1]}]\n")
        f.write(f"frames: {len(frames)}\n")
        f.write(f"missing_scans: {json.dumps(missing)}\n")
        f.write('timestamps: "unix seconds (frames.csv, groundtruth.tum)"\n')
        f.write('body: "the LiDAR frame of lidar/poses.json"\n')
        f.write("calibration:\n")
        for cam, c in zip(cameras, calib):
            f.write(f"  - camera: {json.dumps(cam.name)}\n")
            f.write(f"    time_offset_s: {yaml_number(c['time_offset_s'])}\n")
            f.write(f"    time_offset_spread_ms: {c['offset_spread_ms']:.6g}\n")
            f.write(f"    extrinsic_spread_cm: {c['spread_cm']:.6g}\n")
            f.write(f"    extrinsic_spread_deg: {c['spread_deg']:.6g}\n")
            f.write(f"    extrinsic_spread_cm_no_interpolation: {c['spread_cm_no_interp']:.6g}\n")
            f.write(f"    extrinsic_spread_deg_no_interpolation: {c['spread_deg_no_interp']:.6g}\n")
            f.write(f"    mask_fraction: {c['mask_stats']['fraction']:.6g}\n")
    return {"points": points_total, "scans": scans, "missing": missing}


class Parser(argparse.ArgumentParser):
    def error(self, message):
        sys.stderr.write(f"{PROG}: error: {message} (see --help)\n")
        sys.exit(2)


def main(argv):
    parser = Parser(prog="pandaset_to_pdlvo.py", description=HELP_DESCRIPTION, epilog=HELP_EPILOG,
                    formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sequence", required=True, metavar="DIR",
                        help="the PandaSet sequence folder (holds camera/, lidar/, meta/), e.g. <pandaset>/002")
    parser.add_argument("--out", required=True, metavar="DIR", help="the pdlvo sequence folder to write")
    parser.add_argument("--cameras", default=",".join(DEFAULT_CAMERAS), metavar="NAME,...",
                        help="cameras, comma-separated, in rig order (camera 0 first; a mono run uses "
                             "camera 0); default: %(default)s")
    parser.add_argument("--downscale", type=int, choices=(1, 2), default=1,
                        help="1: the original images; 2: half width and height (2x2 mean); default: 1")
    parser.add_argument("--frames", default=None, metavar="FIRST:LAST",
                        help="the source frames to convert, inclusive, numbered as the files (00..); either "
                             "side may be left out; default: all. The output is renumbered from 0")
    args = parser.parse_args(argv)
    try:
        import_modules()
        return convert(args)
    except InputError as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1
    except OSError as e:
        sys.stderr.write(f"{PROG}: error: {e.filename or '?'}: {e.strerror or e}\n")
        return 1
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
