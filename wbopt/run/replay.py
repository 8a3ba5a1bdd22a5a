"""Watch a run's best motion: re-simulate best.json and render it to best.mp4 and a filmstrip.

    python -m wbopt.run.replay DIR [--fps 20] [--width 320] [--height 240] [--frames 6] [--azimuth 45]

Every arm run writes these at its end unless `video=false`; this command (re)makes them for
a run folder, or for every run below a sweep folder, e.g. at another size.

The run is rebuilt from its own config.yaml, validated first (allow-listed targets only, as
verify does), its best parameters re-simulated, and every 1/fps s of the motion drawn with
MuJoCo's offscreen renderer (EGL, set in wbopt/__init__; `MUJOCO_GL` overrides it): each link is a capsule between
consecutive joint origins (and on to every task frame), the scene's boxes are drawn
translucent red, the task goals as green spheres; a floor at the robot's lowest point. The
URDF meshes are not drawn (MuJoCo cannot load the .dae files), so this shows the kinematics
the constraints see, not the robot's skin. Writes RUN_DIR/best.mp4 (H.264 through
imageio-ffmpeg) and RUN_DIR/best_filmstrip.png (`--frames` evenly spaced instants side by
side, the time printed under none: the first is t = 0, the last t = T), both atomically.
The floating-base stand-up is drawn the same way, with its seat, the floor at z = 0 and the
CoM target as the green sphere.

The options are checked before anything is simulated: --fps a finite number > 0, --width and
--height whole pixels in [16, 4096], --frames >= 1, --azimuth finite; a bad one is one line
`replay: error: --OPTION=VALUE: ...`, exit 2. Each run folder's config.yaml and best.json are
read through wbopt.report.read_run_file, and the folder must take new files: a folder with a
missing, unparsable or wrong-shaped file, a config that fails validation, parameters that do
not fit the experiment, an analytic run (no motion) or a folder it cannot write in is named in
one line `replay: FOLDER/FILE: what is wrong` on stderr and skipped; the others are replayed.
Writes nothing but those two files in each run folder (folders are found without following
links, so none outside DIR).

Exit status: 0 when at least one run was replayed (the skipped ones named on stderr); 2 when
none could be: a bad option, no run below DIR, every folder skipped, or a machine that cannot
render offscreen or encode the video (one line, at the first folder).
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbopt.errors import ConfigError


@dataclass
class Replay:
    """The rendered motion: frames (k, h, w, 3) uint8 at times t (s)."""

    frames: np.ndarray
    t: np.ndarray


class MotionRenderer:
    """Draws robot postures as capsules with MuJoCo; one renderer reused for every frame."""

    LINK_RGBA = (0.25, 0.45, 0.85, 1.0)
    BOX_RGBA = (0.85, 0.25, 0.2, 0.45)
    GOAL_RGBA = (0.1, 0.75, 0.25, 1.0)

    def __init__(self, robot, boxes=(), goals=(), extra_frames=(), width: int = 480, height: int = 360,
                 radius: float = 0.03, azimuth: float = 45.0):
        import mujoco
        import pinocchio as pin

        if width < 16 or height < 16:
            raise ConfigError("--width/--height", [width, height], "must be at least 16 pixels")
        self.mj, self.pin, self.robot, self.radius = mujoco, pin, robot, float(radius)
        self.azimuth = float(azimuth)  # deg, MuJoCo's free camera: 0 looks along +x
        self.boxes, self.goals = list(boxes), [np.asarray(g, float) for g in goals]
        model = robot.model
        self.segments = [(model.parents[j], j) for j in range(2, model.njoints)]  # joint → joint
        self.frame_links = [(model.frames[f].parentJoint, f) for f in extra_frames]  # joint → task frame
        self.spec_model = mujoco.MjModel.from_xml_string(
            '<mujoco><visual><global offwidth="%d" offheight="%d"/>'
            '<headlight ambient=".45 .45 .45" diffuse=".55 .55 .55" specular=".1 .1 .1"/></visual>'
            '<asset><texture type="skybox" builtin="gradient" rgb1="1 1 1" rgb2=".75 .8 .88" width="16" height="16"/>'
            '</asset><worldbody><light pos="0 0 4" dir="0 0 -1" directional="true"/></worldbody></mujoco>'
            % (width, height))
        self.data = mujoco.MjData(self.spec_model)
        self.renderer = mujoco.Renderer(self.spec_model, height, width)
        self.camera = mujoco.MjvCamera()
        self.pin_data = model.createData()

    def joint_positions(self, q) -> tuple[np.ndarray, np.ndarray]:
        """World positions (m) of every joint origin and of every extra frame at configuration q."""
        model, data = self.robot.model, self.pin_data
        self.pin.forwardKinematics(model, data, np.asarray(q, float))
        self.pin.updateFramePlacements(model, data)
        joints = np.array([data.oMi[j].translation.copy() for j in range(model.njoints)])
        frames = np.array([data.oMf[f].translation.copy() for _, f in self.frame_links]).reshape(-1, 3)
        return joints, frames

    def aim(self, postures, floor: float | None = None) -> None:
        """A fixed camera that sees every posture, the boxes and the goals; the floor at `floor` (m)
        or just under the lowest point."""
        pts = [self.joint_positions(q)[0] for q in postures]
        pts += [np.array([b.center - b.half, b.center + b.half]) for b in self.boxes]
        pts += [g[None] for g in self.goals]
        allp = np.vstack(pts)
        lo, hi = allp.min(axis=0), allp.max(axis=0)
        self.floor = float(lo[2]) - 0.02 if floor is None else float(floor)
        self.camera.lookat[:] = 0.5 * (lo + hi)
        self.extent = float(np.linalg.norm(hi - lo))
        self.camera.distance = 1.1 * self.extent + 0.2
        self.camera.azimuth, self.camera.elevation = self.azimuth, -25.0

    def _add(self, scene, geom_type, size, pos, rgba, mat=None, connect=None) -> None:
        if scene.ngeom >= scene.maxgeom:
            return
        g = scene.geoms[scene.ngeom]
        self.mj.mjv_initGeom(g, geom_type, np.asarray(size, float), np.asarray(pos, float),
                             (np.eye(3) if mat is None else mat).reshape(-1), np.asarray(rgba, np.float32))
        if connect is not None:
            self.mj.mjv_connector(g, geom_type, self.radius, connect[0], connect[1])
        scene.ngeom += 1

    def draw(self, q) -> np.ndarray:
        mj = self.mj
        self.renderer.update_scene(self.data, camera=self.camera)
        scene = self.renderer.scene
        for flag in (mj.mjtRndFlag.mjRND_SHADOW, mj.mjtRndFlag.mjRND_REFLECTION):
            scene.flags[flag] = 0  # llvmpipe (software GL) renders each of these at a cost
        joints, frames = self.joint_positions(q)
        c = self.camera.lookat
        self._add(scene, mj.mjtGeom.mjGEOM_PLANE, [self.extent, self.extent, 0.05], [c[0], c[1], self.floor],
                  (0.78, 0.78, 0.74, 1))
        for box in self.boxes:
            self._add(scene, mj.mjtGeom.mjGEOM_BOX, box.half, box.center, self.BOX_RGBA)
        for goal in self.goals:
            self._add(scene, mj.mjtGeom.mjGEOM_SPHERE, [0.025] * 3, goal, self.GOAL_RGBA)
        for parent, child in self.segments:
            if np.linalg.norm(joints[child] - joints[parent]) > 1e-3:
                self._add(scene, mj.mjtGeom.mjGEOM_CAPSULE, [0, 0, 0], [0, 0, 0], self.LINK_RGBA,
                          connect=(joints[parent], joints[child]))
        for (joint, _), p in zip(self.frame_links, frames):
            if np.linalg.norm(p - joints[joint]) > 1e-3:
                self._add(scene, mj.mjtGeom.mjGEOM_CAPSULE, [0, 0, 0], [0, 0, 0], self.LINK_RGBA,
                          connect=(joints[joint], p))
        for p in joints[1:]:
            self._add(scene, mj.mjtGeom.mjGEOM_SPHERE, [1.3 * self.radius] * 3, p, (0.15, 0.15, 0.2, 1))
        return self.renderer.render().copy()

    def close(self) -> None:
        self.renderer.close()


def render_motion(robot, t, q, boxes=(), goals=(), extra_frames=(), fps: float = 20.0, width: int = 320,
                  height: int = 240, azimuth: float = 45.0, floor: float | None = None) -> Replay:
    """Frames every 1/fps s of the recorded motion (t, q), the last instant always included."""
    if not fps > 0:
        raise ConfigError("--fps", fps, "must be > 0")
    t = np.asarray(t, float)
    picks = np.unique(np.append(np.searchsorted(t, np.arange(t[0], t[-1], 1.0 / fps)), len(t) - 1))
    renderer = MotionRenderer(robot, boxes, goals, extra_frames, width, height, azimuth=azimuth)
    try:
        renderer.aim(q[picks], floor)
        frames = np.stack([renderer.draw(q[k]) for k in picks])
    finally:
        renderer.close()
    return Replay(frames, t[picks])


def filmstrip(replay: Replay, count: int = 6) -> np.ndarray:
    """`count` evenly spaced frames side by side, separated by white 4-pixel gaps."""
    if count < 1:
        raise ConfigError("--frames", count, "must be >= 1")
    idx = np.unique(np.linspace(0, len(replay.frames) - 1, count).round().astype(int))
    gap = np.full((replay.frames.shape[1], 4, 3), 255, np.uint8)
    parts = []
    for k in idx:
        parts += [replay.frames[k], gap]
    return np.hstack(parts[:-1])


def write_video(path: Path, frames: np.ndarray, fps: float) -> None:
    import imageio.v2 as imageio

    from wbopt.run.tables import atomic_write

    def write(tmp):
        named = f"{tmp}.mp4"  # ffmpeg picks the container from the extension
        try:
            with imageio.get_writer(named, format="FFMPEG", fps=fps, codec="libx264", macro_block_size=8,
                                    pixelformat="yuv420p") as w:
                for frame in frames:
                    w.append_data(frame)
            os.replace(named, tmp)
        finally:
            if os.path.exists(named):
                os.unlink(named)

    atomic_write(path, write)


def write_png(path: Path, image: np.ndarray) -> None:
    import imageio.v2 as imageio

    from wbopt.run.tables import atomic_write

    atomic_write(path, lambda tmp: imageio.imwrite(tmp, image, format="PNG"))


def _drawables(exp) -> dict:
    """What render_motion draws for an arm experiment or the stand-up."""
    problem = exp.problem
    if hasattr(problem, "plant"):  # the floating-base stand-up: its seat, the floor at z = 0, the CoM target
        from wbopt.sim import Box

        seat = problem.plant.model.geom("seat")  # MuJoCo box sizes are half sizes
        return {"boxes": [Box("seat", list(seat.pos), list(2 * np.asarray(seat.size)))], "goals": [problem.com_target],
                "extra_frames": [], "floor": 0.0}
    from wbopt.tasks import FramePositionTask

    tasks = [t for t in problem.controller.tasks if isinstance(t, FramePositionTask)]
    return {"boxes": list(exp.scene.values()), "goals": [t.goal for t in tasks],
            "extra_frames": [t.frame_id for t in tasks], "floor": None}


def render_best(exp, x, folder: Path, fps: float = 20.0, width: int = 320, height: int = 240,
                frames: int = 6, azimuth: float = 45.0, traj=None) -> dict:
    """Draw parameters x of a built experiment (their rollout `traj` when the caller already has it,
    else re-simulated); write best.mp4 and best_filmstrip.png in folder."""
    traj = exp.problem.simulate(x) if traj is None else traj
    if getattr(traj, "q", None) is None or len(traj.q) == 0:
        raise ConfigError("best.json parameters", "-", "the rollout recorded no configurations to draw")
    replay = render_motion(exp.robot, traj.t, traj.q, fps=fps, width=width, height=height, azimuth=azimuth,
                           **_drawables(exp))
    write_video(Path(folder) / "best.mp4", replay.frames, fps)
    write_png(Path(folder) / "best_filmstrip.png", filmstrip(replay, frames))
    return {"folder": str(folder), "frames": len(replay.frames), "seconds": float(replay.t[-1] - replay.t[0])}


def is_replayable(cfg) -> bool:
    """Robot experiments have a motion to draw; analytic problems have none."""
    return cfg.get("problem") is None


MAX_PIXELS = 4096  # per side: larger frames exhaust the offscreen buffer and the encoder long before they help


def check_render_options(fps: float, width: int, height: int, frames: int, azimuth: float) -> None:
    """The drawing options, before anything is simulated: ConfigError naming the first bad one."""
    if not (np.isfinite(fps) and fps > 0):
        raise ConfigError("--fps", fps, "must be a finite number > 0 (frames per second)")
    for name, value in (("--width", width), ("--height", height)):
        if not 16 <= value <= MAX_PIXELS:
            raise ConfigError(name, value, f"must be between 16 and {MAX_PIXELS} pixels")
    if frames < 1:
        raise ConfigError("--frames", frames, "must be >= 1")
    if not np.isfinite(azimuth):
        raise ConfigError("--azimuth", azimuth, "must be a finite angle (deg)")


class RenderFailure(RuntimeError):
    """This machine cannot draw or encode (no offscreen GL, no ffmpeg): the same for every folder."""


def _skip(path, problem: str):
    from wbopt.report import RunFileError

    return RunFileError(path, problem)


def _check_writable(folder: Path) -> None:
    """The folder takes the two new files: checked before simulating, so no rollout is lost to it."""
    import tempfile

    for name in ("best.mp4", "best_filmstrip.png"):
        target = folder / name
        if target.is_dir() or (target.exists() and not target.is_file()):
            raise _skip(target, "exists and is not a regular file; not replaced")
    try:
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".best.mp4.", suffix=".probe")
    except OSError as exc:
        raise _skip(folder / "best.mp4", f"cannot be written ({exc.strerror})") from None
    os.close(fd)
    os.unlink(probe)


def _parameters(folder: Path, best: dict) -> np.ndarray:
    x = best.get("parameters")
    if not (isinstance(x, list) and x and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x)):
        shown = x if not isinstance(x, list) or len(x) <= 4 else f"a list of {len(x)} items"
        raise _skip(folder / "best.json", f"'parameters'={shown!r}: expected a list of numbers")
    x = np.asarray(x, float)
    if not np.isfinite(x).all():
        raise _skip(folder / "best.json", "'parameters' holds a NaN or an infinity")
    return x


def replay_run(folder: Path, fps: float = 20.0, width: int = 320, height: int = 240, frames: int = 6,
               azimuth: float = 45.0) -> dict:
    """Rebuild the run from its folder (validated first) and render its best. A broken folder raises
    wbopt.report.RunFileError naming its file; a machine that cannot render raises RenderFailure."""
    import mujoco
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from wbopt.report import read_run_file
    from wbopt.run.build import build_experiment
    from wbopt.run.validate import validate_config

    folder = Path(folder)
    check_render_options(fps, width, height, frames, azimuth)
    cfg = read_run_file(folder, "config.yaml")
    try:
        validate_config(cfg)  # someone else's folder: allowed targets only, before building anything
    except (ConfigError, OmegaConfBaseException) as exc:
        raise _skip(folder / "config.yaml", (str(exc) or type(exc).__name__).splitlines()[0]) from None
    except (AttributeError, TypeError, ValueError) as exc:  # a node of the wrong kind trips the validator itself
        raise _skip(folder / "config.yaml", f"does not validate ({type(exc).__name__}: "
                                            f"{(str(exc) or '-').splitlines()[0]})") from None
    if not is_replayable(cfg):
        raise _skip(folder / "config.yaml", f"experiment_name={cfg.get('experiment_name')!r}: "
                                            "an analytic problem has no motion to replay")
    best = read_run_file(folder, "best.json")
    x = _parameters(folder, best)
    _check_writable(folder)
    try:
        exp = build_experiment(cfg)
    except (ConfigError, HydraException, OmegaConfBaseException) as exc:
        raise _skip(folder / "config.yaml", (str(exc) or type(exc).__name__).splitlines()[0]) from None
    if x.shape != (exp.problem.dimension,):
        raise _skip(folder / "best.json", f"'parameters' holds {len(x)} values; the experiment has "
                                          f"{exp.problem.dimension}")
    traj = exp.problem.simulate(x)
    if getattr(traj, "q", None) is None or len(traj.q) == 0:
        raise _skip(folder / "best.json", "the rollout of its parameters recorded no configurations to draw")
    try:
        info = render_best(exp, x, folder, fps, width, height, frames, azimuth, traj=traj)
    except (mujoco.FatalError, ImportError, RuntimeError, OSError) as exc:  # no GL or ffmpeg on this machine
        raise RenderFailure(" ".join(str(exc).split())[:300]) from exc
    return info | {"feasible": bool(best["feasible"])}


def main(argv=None) -> int:
    from wbopt.report import OneLineParser, RunFileError

    ap = OneLineParser("replay", description=__doc__.splitlines()[0], prog="python -m wbopt.run.replay")
    ap.add_argument("dir", type=Path, help="a run folder (with best.json), or a sweep folder: every finished run below")
    ap.add_argument("--fps", type=float, default=20.0)
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=240)
    ap.add_argument("--frames", type=int, default=6, help="instants in the filmstrip")
    ap.add_argument("--azimuth", type=float, default=45.0, help="camera azimuth (deg; 0 looks along +x)")
    args = ap.parse_args(argv)
    try:
        check_render_options(args.fps, args.width, args.height, args.frames, args.azimuth)
    except ConfigError as exc:
        print(f"replay: error: {exc}", file=sys.stderr)
        return 2
    folders = run_folders(args.dir)
    if not folders:
        print(f"replay: error: no best.json below {args.dir}", file=sys.stderr)
        return 2
    done = 0
    for folder in folders:
        try:
            print(replay_run(folder, args.fps, args.width, args.height, args.frames, args.azimuth))
            done += 1
        except RunFileError as exc:
            print(f"replay: {exc}", file=sys.stderr)
        except RenderFailure as exc:
            print(f"replay: error: {folder}: cannot render or encode here: {exc}", file=sys.stderr)
            return 2
    return 0 if done else 2


def run_folders(root: Path) -> list[Path]:
    """Every run folder below root (wbopt.report.run_folders) with a best.json, or without one
    where its status.json says done or cannot be read, so that replay_run names the missing file
    instead of passing over the run; a run still going or failed has nothing to replay yet."""
    from wbopt.report import RunFileError, read_run_file
    from wbopt.report import run_folders as candidates

    found = []
    for folder in candidates(root):
        if not (folder / "best.json").exists():
            try:
                if read_run_file(folder, "status.json")["status"] != "done":
                    continue
            except RunFileError:
                pass
        found.append(folder)
    return found


if __name__ == "__main__":
    sys.exit(main())
