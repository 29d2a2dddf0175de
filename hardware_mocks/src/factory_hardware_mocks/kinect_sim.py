"""What a Kinect v1 sees, ROS-free: a pinhole depth camera over a team's floor, boxes and robots
(vertical cylinders), with the sensor's faults: depth noise growing with z^2, disparity
quantisation, missing depth at depth edges and in the left band, random dropouts, a range
limit. Seeded: the same seed and world give the same frames.

Frames (REP 103): the body frame `<team>/kinect_link` (x forward, y left, z up) sits at
`body_pose` = (x, y, z, roll, pitch, yaw) in `<team>/workspace`, R = Rz(yaw) Ry(pitch) Rx(roll);
clouds are in its optical frame `<team>/kinect_optical_frame` (z forward, x right, y down)."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np

from factory_planning.scenario import Cell, Workspace

Pose6 = Tuple[float, float, float, float, float, float]   # x, y, z [m], roll, pitch, yaw [rad]

DEPTH_NOISE = 2.85e-3      # sigma = DEPTH_NOISE * z^2 [m], Kinect v1
BASELINE_M = 0.075         # projector-camera baseline [m]
DISPARITY_STEP = 1.0 / 8   # [px] the Kinect v1 reports disparity in eighths of a pixel


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rz(yaw) @ Ry(pitch) @ Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


# the optical frame in the body frame: z forward = body x, x right = body -y, y down = body -z
OPTICAL_IN_BODY = rotation(-math.pi / 2, 0.0, -math.pi / 2)


def rpy(r: np.ndarray) -> Tuple[float, float, float]:
    """roll, pitch, yaw of a rotation matrix (inverse of `rotation`)."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2, 0])))
    return math.atan2(r[2, 1], r[2, 2]), pitch, math.atan2(r[1, 0], r[0, 0])


def optical_pose(body: Pose6) -> Pose6:
    """The optical frame's pose in the workspace for a kinect_link pose (what detect_obstacles takes)."""
    r = rotation(*body[3:]) @ OPTICAL_IN_BODY
    return (body[0], body[1], body[2]) + rpy(r)


@dataclass(frozen=True)
class PinholeModel:
    width: int = 640
    height: int = 480
    fx: float = 525.0      # [px] Kinect v1 registered depth (the RGB camera's model)
    fy: float = 525.0
    cx: float = 319.5
    cy: float = 239.5

    @classmethod
    def from_camera_info(cls, info: Dict, where: str) -> "PinholeModel":
        """From a ROS camera calibration YAML (camera_info_manager's format)."""
        try:
            k = [float(v) for v in info["camera_matrix"]["data"]]
            model = cls(int(info["image_width"]), int(info["image_height"]), k[0], k[4], k[2], k[5])
        except (KeyError, TypeError, ValueError, IndexError) as err:
            raise ValueError(f"{where}: not a camera calibration (image_width, image_height, "
                             f"camera_matrix.data with 9 numbers): {err!r}") from None
        if model.width <= 0 or model.height <= 0 or model.fx <= 0 or model.fy <= 0:
            raise ValueError(f"{where}: image size and focal lengths must be positive, found "
                             f"{model.width}x{model.height}, fx {model.fx}, fy {model.fy}")
        return model


@dataclass(frozen=True)
class Box:
    """Axis-aligned in the workspace frame [m]."""
    min_x: float
    min_y: float
    min_z: float
    max_x: float
    max_y: float
    max_z: float

    def corners(self) -> np.ndarray:
        return np.array([[x, y, z] for x in (self.min_x, self.max_x) for y in (self.min_y, self.max_y)
                         for z in (self.min_z, self.max_z)])


@dataclass(frozen=True)
class Cylinder:
    """A robot: vertical, on the floor, at (x, y) of the workspace frame [m]."""
    x: float
    y: float
    radius: float
    height: float

    def bounds(self) -> Box:
        return Box(self.x - self.radius, self.y - self.radius, 0.0, self.x + self.radius,
                   self.y + self.radius, self.height)


def project(model: PinholeModel, body_pose: Sequence[float], points: np.ndarray) -> np.ndarray:
    """Workspace points -> (u, v, depth) rows for a camera whose kinect_link is at body_pose."""
    r = rotation(*body_pose[3:]) @ OPTICAL_IN_BODY
    p = (np.asarray(points, dtype=np.float64) - np.asarray(body_pose[:3])) @ r   # into optical
    z = p[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.stack([model.fx * p[:, 0] / z + model.cx, model.fy * p[:, 1] / z + model.cy, z], axis=1)


def default_body_pose(width_m: float, height_m: float, model: PinholeModel = PinholeModel(),
                      max_depth_m: float = 3.5, far_depth_m: float = 4.0) -> Pose6:
    """A mounting that sees the whole grid, deterministic. First south of it, centred, looking
    north at its middle with the nearest farthest corner (depth noise grows with z^2), every
    corner within max_depth_m; a floor too large for that gets a mounting anywhere from south
    of it to straight above its middle, looking at its middle, every corner within
    far_depth_m. Raises ValueError when no mounting sees the whole floor within far_depth_m."""
    corners = np.array([[0, 0, 0], [width_m, 0, 0], [0, height_m, 0], [width_m, height_m, 0]])

    def nearest(backs: Sequence[float], depth_limit: float) -> Optional[Pose6]:
        best = None
        for h10 in range(15, 60):
            h = h10 / 10.0
            for back in backs:
                pose = (width_m / 2, -back, h, 0.0, math.atan2(h, back + height_m / 2), math.pi / 2)
                uvz = project(model, pose, corners)
                if np.all((uvz[:, 2] > 0) & (uvz[:, 2] < depth_limit) & (uvz[:, 0] > 10)
                          & (uvz[:, 0] < model.width - 10) & (uvz[:, 1] > 5)
                          & (uvz[:, 1] < model.height - 5)):
                    if best is None or uvz[:, 2].max() < best[0] - 1e-9:
                        best = (uvz[:, 2].max(), pose)
        return tuple(round(v, 4) for v in best[1]) if best else None

    pose = nearest([b / 10.0 for b in range(4, 16, 2)], max_depth_m)
    if pose is None:
        # back = -height/2 is straight above the middle, looking down
        pose = nearest([b / 20.0 for b in range(-int(round(height_m * 10)), 33)], far_depth_m)
    if pose is None:
        raise ValueError(f"no Kinect mounting sees all of a {width_m:g} x {height_m:g} m floor "
                         f"within its {far_depth_m:g} m range")
    return pose


class KinectSim:
    def __init__(self, model: PinholeModel, body_pose: Sequence[float], depth_noise: float = DEPTH_NOISE,
                 dropout: float = 0.005, seed: int = 1, min_range: float = 0.5, max_range: float = 4.5,
                 edge_jump: float = 0.04, dead_columns: int = 8, quantise: bool = True) -> None:
        self.model = model
        self.body_pose = tuple(float(v) for v in body_pose)
        self.depth_noise, self.dropout = depth_noise, dropout
        self.min_range, self.max_range = min_range, max_range
        self.edge_jump, self.dead_columns, self.quantise = edge_jump, dead_columns, quantise
        self.rng = np.random.default_rng(seed)
        self.r = rotation(*self.body_pose[3:]) @ OPTICAL_IN_BODY   # optical -> workspace
        self.origin = np.array(self.body_pose[:3])
        u, v = np.meshgrid(np.arange(model.width, dtype=np.float64), np.arange(model.height, dtype=np.float64))
        self.rays = np.stack([(u - model.cx) / model.fx, (v - model.cy) / model.fy, np.ones_like(u)], axis=-1)
        self.dirs = self.rays @ self.r.T                              # workspace directions, z_optical = 1

    def project(self, points: np.ndarray) -> np.ndarray:
        """Workspace points -> (u, v, depth) rows."""
        return project(self.model, self.body_pose, points)

    def _window(self, box: Box) -> Tuple[slice, slice]:
        """The image rows/columns a box can cover (all of them if it reaches behind the camera)."""
        uvz = self.project(box.corners())
        if np.any(uvz[:, 2] <= 0.05):
            return slice(0, self.model.height), slice(0, self.model.width)
        u0, u1 = int(max(0, math.floor(uvz[:, 0].min()))), int(min(self.model.width, math.ceil(uvz[:, 0].max()) + 1))
        v0, v1 = int(max(0, math.floor(uvz[:, 1].min()))), int(min(self.model.height, math.ceil(uvz[:, 1].max()) + 1))
        return slice(v0, max(v0, v1)), slice(u0, max(u0, u1))

    def true_depth(self, boxes: Sequence[Box], cylinders: Sequence[Cylinder]) -> np.ndarray:
        """Depth [m] of the first surface along every pixel's ray; inf where nothing is hit."""
        o, d = self.origin, self.dirs
        with np.errstate(divide="ignore", invalid="ignore"):
            depth = np.where(d[..., 2] < -1e-12, -o[2] / d[..., 2], np.inf)
            for b in boxes:
                rows, cols = self._window(b)
                dd = d[rows, cols]
                lo, hi = np.array([b.min_x, b.min_y, b.min_z]), np.array([b.max_x, b.max_y, b.max_z])
                ta, tb = (lo - o) / dd, (hi - o) / dd
                t0 = np.max(np.minimum(ta, tb), axis=-1)
                t1 = np.min(np.maximum(ta, tb), axis=-1)
                hit = (t1 >= t0) & (t0 > 0)
                depth[rows, cols] = np.where(hit, np.minimum(depth[rows, cols], t0), depth[rows, cols])
            for c in cylinders:
                rows, cols = self._window(c.bounds())
                dd = d[rows, cols]
                ox, oy = o[0] - c.x, o[1] - c.y
                a = dd[..., 0] ** 2 + dd[..., 1] ** 2
                bq = 2 * (ox * dd[..., 0] + oy * dd[..., 1])
                cq = ox * ox + oy * oy - c.radius ** 2
                disc = bq * bq - 4 * a * cq
                t_side = (-bq - np.sqrt(np.maximum(disc, 0))) / (2 * a)
                z_side = o[2] + t_side * dd[..., 2]
                side = (disc >= 0) & (t_side > 0) & (z_side >= 0) & (z_side <= c.height)
                t_top = (c.height - o[2]) / dd[..., 2]
                xt, yt = ox + t_top * dd[..., 0], oy + t_top * dd[..., 1]
                top = (t_top > 0) & (xt * xt + yt * yt <= c.radius ** 2)
                t = np.minimum(np.where(side, t_side, np.inf), np.where(top, t_top, np.inf))
                depth[rows, cols] = np.minimum(depth[rows, cols], t)
        return depth

    def frame(self, boxes: Sequence[Box], cylinders: Sequence[Cylinder]) -> np.ndarray:
        """One organised cloud (height, width, 3) float32 in the optical frame, NaN = no return."""
        depth = self.true_depth(boxes, cylinders)
        valid = np.isfinite(depth) & (depth >= self.min_range) & (depth <= self.max_range)
        z = np.where(valid, depth, 1.0)
        z = z + self.rng.standard_normal(z.shape) * self.depth_noise * z * z
        if self.quantise:
            fb = self.model.fx * BASELINE_M
            disparity = np.round(fb / np.maximum(z, 1e-3) / DISPARITY_STEP) * DISPARITY_STEP
            z = fb / np.maximum(disparity, DISPARITY_STEP)
        # the projector's shadow and mixed pixels: no depth next to a depth step
        jump = self.edge_jump * depth.clip(max=10.0)
        edge = np.zeros_like(valid)
        dx = np.abs(np.diff(np.where(np.isfinite(depth), depth, 100.0), axis=1)) > jump[:, 1:]
        dy = np.abs(np.diff(np.where(np.isfinite(depth), depth, 100.0), axis=0)) > jump[1:, :]
        edge[:, 1:] |= dx
        edge[:, :-1] |= dx
        edge[1:, :] |= dy
        edge[:-1, :] |= dy
        valid &= ~edge
        valid[:, :self.dead_columns] = False
        valid &= self.rng.random(z.shape) >= self.dropout
        cloud = (self.rays * z[..., None]).astype(np.float32)
        cloud[~valid] = np.nan
        return cloud

    def to_workspace(self, cloud: np.ndarray) -> np.ndarray:
        """An optical-frame cloud in the workspace frame (for checks)."""
        return cloud.reshape(-1, 3).astype(np.float64) @ self.r.T + self.origin


def cell_box(workspace: Workspace, cell: Cell, height: float, inset: float) -> Box:
    """A block over a cell of the workspace (DESIGN section 3 cells), `inset` in from its sides."""
    cx, cy = workspace.cell_centre_local(cell)
    half = workspace.cell_size / 2 - inset
    return Box(cx - half, cy - half, 0.0, cx + half, cy + half, height)


class World:
    """The mock's obstacles: the scenario's (fixed) and those added at run time (by name)."""

    def __init__(self, workspace: Workspace, static_height: float = 0.25, inset: float = 0.05,
                 obstacle_height: float = 0.20) -> None:
        self.workspace = workspace
        self.inset, self.obstacle_height = inset, obstacle_height
        self.static = [cell_box(workspace, c, static_height, inset) for c in sorted(workspace.obstacles)]
        self.added: Dict[str, Box] = {}
        self._count = 0

    def add(self, name: str, cell: Optional[Cell], height: float, box: Sequence[float]) -> str:
        """Adds a block over `cell` (or `box` when cell is None); returns its name. ValueError names the problem."""
        ws = self.workspace
        if cell is not None:
            if not ws.inside(cell):
                raise ValueError(f"cell ({cell[0]},{cell[1]}) is off the {ws.width}x{ws.height} grid")
            if height < 0:
                raise ValueError(f"height {height} m is negative")
            b = cell_box(ws, cell, height or self.obstacle_height, self.inset)
        else:
            if len(box) != 6:
                raise ValueError(f"box has {len(box)} numbers; give min_x, min_y, min_z, max_x, max_y, max_z [m] "
                                 "or a cell")
            if not all(math.isfinite(v) for v in box) or not (box[0] < box[3] and box[1] < box[4] and box[2] < box[5]):
                raise ValueError(f"box {list(box)} is empty or not finite: each min must be below its max")
            b = Box(*[float(v) for v in box])
        if not name:
            self._count += 1
            name = f"obstacle_{self._count}"
            while name in self.added:
                self._count += 1
                name = f"obstacle_{self._count}"
        elif name in self.added:
            raise ValueError(f"an obstacle named '{name}' exists; remove it first or use another name")
        self.added[name] = b
        return name

    def remove(self, name: str, cell: Optional[Cell]) -> List[str]:
        if name:
            if name not in self.added:
                raise ValueError(f"no added obstacle named '{name}' (added: {', '.join(sorted(self.added)) or 'none'})")
            del self.added[name]
            return [name]
        if cell is None:
            raise ValueError("give a name or a cell")
        gone = [n for n, b in self.added.items()
                if self.workspace.cell_at_local(((b.min_x + b.max_x) / 2, (b.min_y + b.max_y) / 2)) == tuple(cell)]
        if not gone:
            raise ValueError(f"no added obstacle over cell ({cell[0]},{cell[1]})")
        for n in gone:
            del self.added[n]
        return sorted(gone)

    def boxes(self) -> List[Box]:
        return self.static + [self.added[n] for n in sorted(self.added)]
