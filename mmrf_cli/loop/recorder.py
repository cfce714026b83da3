"""A video of a run: frames rendered every 1/fps of simulated time, each captioned with the
simulated time, the framework, the current subtask and the last event, written as MP4
(imageio with the ffmpeg that imageio-ffmpeg ships) or GIF (Pillow).

The recorder is a :class:`~mmrf_cli.loop.pacing.StepWatcher`: at each frame's time it copies the
world's state (:meth:`~mmrf_cli.sim.world.World.snapshot` without pybullet's in-memory state,
about 0.2 ms) and changes nothing, so a recorded run under the model clock gives the result an
unrecorded one gives, event for event. A renderer process holds a world of its own of the same
scenario and seed; it puts each copied state into it, renders, captions and encodes, on the
other core while the run goes on. A frame costs it about 13 ms at 320x240, most of it
pybullet's software renderer (a frame whose scene has not moved reuses the last image); the
run itself, about 0.3 ms.
"""

from __future__ import annotations

import functools
import multiprocessing
import os
import queue
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mmrf_cli.components.worker_lifetime import bind_to_parent, starting_workers
from mmrf_cli.core.closing import Closing
from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.camera import Camera, render

if TYPE_CHECKING:
    import numpy as np

    from mmrf_cli.core.snapshot import WorldSnapshot
    from mmrf_cli.loop.episode_record import View
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.sim.world import World

#: Video formats by file suffix.
FORMATS = (".mp4", ".gif")
DEFAULT_FPS = 10.0
DEFAULT_SIZE = (320, 240)
#: How long the end of a recording waits for the renderer's next word before it gives up [s].
RENDERER_TIMEOUT = 120.0


class VideoRecorder(Closing):
    """Records a run of ``scenario`` (seed ``seed``) into ``path``.

    Args:
        path: the video file, ``.mp4`` or ``.gif``.
        scenario, seed: what the run runs: the renderer builds the same world.
        camera: the view, its target set (:meth:`mmrf_cli.sim.camera.Camera.aimed`).
        framework: shown on every frame.
        fps: frames per simulated second; the video plays at that rate, so at real time.
        size: (width, height) [px]; even numbers (H.264 needs them).

    Raises:
        MmrfError: an unknown suffix, a size that is not even or too small, fps <= 0.
    """

    def __init__(
        self,
        path: Path,
        scenario: Scenario,
        seed: int,
        camera: Camera,
        framework: str,
        *,
        fps: float = DEFAULT_FPS,
        size: tuple[int, int] = DEFAULT_SIZE,
    ) -> None:
        path = Path(path)
        if path.suffix.lower() not in FORMATS:
            raise MmrfError(
                f"{path}: a video is {' or '.join(FORMATS)}, not {path.suffix or 'no suffix'!r}"
            )
        width, height = size
        if width < 64 or height < 48 or width % 2 or height % 2:
            raise MmrfError(f"video size {width}x{height}: use even numbers, at least 64x48 px")
        if not fps > 0:
            raise MmrfError(f"frame rate {fps:g}: it must be > 0 frames per second")
        self.path, self.framework, self.fps = path, framework, fps
        self.frames = 0  # frames sent to the renderer
        self._next = 0.0
        ctx = multiprocessing.get_context("spawn")
        self._jobs: Any = ctx.Queue()  # unbounded: the run never waits for the renderer
        self._reports: Any = ctx.Queue()
        self._proc = ctx.Process(
            target=_render_loop,
            args=(
                os.getpid(),
                scenario,
                seed,
                camera,
                (width, height),
                fps,
                framework,
                path,
                self._jobs,
                self._reports,
            ),
            daemon=True,
        )
        with starting_workers():  # Ctrl-C is the parent's: see worker_lifetime
            self._proc.start()
        self._open = True

    def __call__(self, world: World, view: View, t: float) -> None:
        """Sends a frame to the renderer when its time has come (``t``: simulated seconds)."""
        if t + 1e-9 < self._next:
            return
        self._next += 1.0 / self.fps
        while self._next <= t:  # a step longer than a frame (never at 240 Hz) skips frames
            self._next += 1.0 / self.fps
        current = next(
            (str(st) for i, st in enumerate(view.nominal) if view.status.get(i) == "current"),
            "-",
        )
        last = view.events[-1] if view.events else None
        bottom = f"{last.t:.1f} s {last.level}: {last.detail}" if last else ""
        top = f"t = {t:6.1f} s   {self.framework}   {current}"
        self._jobs.put((world.snapshot(exact=False), top, bottom))
        self.frames += 1

    def finish(self, progress: Callable[[int, int], None] | None = None) -> Path:
        """Waits for the renderer to encode every frame and write the file.

        Args:
            progress: called with (frames encoded, frames) as the encoding goes.

        Returns:
            The file written.

        Raises:
            MmrfError: no frame was recorded, or the renderer failed (its reason).
        """
        if not self._open:
            raise MmrfError(f"{self.path}: the recording is already closed")
        self._jobs.put(None)
        try:
            quiet = 0.0
            while True:
                try:
                    kind, value = self._reports.get(timeout=0.5)
                except queue.Empty:
                    quiet += 0.5
                    if not self._proc.is_alive():
                        raise MmrfError(
                            f"{self.path}: the renderer process ended "
                            f"(exit code {self._proc.exitcode}) before the video was written"
                        ) from None
                    if quiet >= RENDERER_TIMEOUT:
                        raise MmrfError(
                            f"{self.path}: the renderer said nothing for {RENDERER_TIMEOUT:g} s"
                        ) from None
                    continue
                quiet = 0.0
                if kind == "frame" and progress is not None:
                    progress(value, self.frames)
                elif kind == "error":
                    raise MmrfError(f"{self.path}: the video could not be written: {value}")
                elif kind == "done":
                    break
        finally:
            self.close()
        if self.frames == 0:
            raise MmrfError(f"{self.path}: no frame was recorded; the run ended before it moved")
        return self.path

    def close(self) -> None:
        """Stops the renderer (at once, if :meth:`finish` did not wait for it)."""
        if not self._open:
            return
        self._open = False
        self._proc.join(timeout=5.0)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join()
        self._jobs.close()
        self._reports.close()


def _render_loop(
    parent: int,
    scenario: Scenario,
    seed: int,
    camera: Camera,
    size: tuple[int, int],
    fps: float,
    framework: str,
    path: Path,
    jobs: Any,
    reports: Any,
) -> None:
    """The renderer process: each job's state into its own world, rendered and encoded."""
    bind_to_parent(parent)
    from mmrf_cli.sim.world import World

    try:
        with World(scenario, seed=seed) as world:
            sink = _Sink(path, fps)
            done = 0
            last_key: tuple | None = None
            image = None
            while True:
                job = jobs.get()
                if job is None:
                    break
                snapshot, top, bottom = job
                key = _scene_key(snapshot)
                if key != last_key:  # a still scene (the robot waiting) is drawn once
                    world.restore(snapshot)
                    image = render(world.client, camera, *size)
                    last_key = key
                sink.add(_captioned(image, size, top, bottom))
                done += 1
                reports.put(("frame", done))
            if done:
                sink.close()
        reports.put(("done", done))
    except Exception as exc:  # the parent reports it; a traceback here would say nothing more
        reports.put(("error", f"{type(exc).__name__}: {exc}"))


def _scene_key(snapshot: WorldSnapshot) -> tuple:
    """What a frame shows of a state: poses and joints to 0.1 mm and 1e-4 rad, far below a
    pixel (about 2 mm at 320x240 across the table)."""
    blocks = tuple(
        (name, *(round(v, 4) for v in s.position + s.orientation)) for name, s in snapshot.blocks
    )
    obstacles = tuple(
        (name, *(round(v, 4) for v in s.position + s.orientation)) for name, s in snapshot.obstacles
    )
    joints = tuple(round(v, 4) for v in snapshot.joint_positions)
    return blocks, obstacles, joints, snapshot.hands


class _Sink:
    """The encoder: MP4 frames go to ffmpeg as they come; GIF frames wait for the end."""

    def __init__(self, path: Path, fps: float) -> None:
        self.path, self.fps = path, fps
        self._gif: list[Any] | None = None
        self._writer: Any = None
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.suffix.lower() == ".gif":
            self._gif = []
        else:
            import imageio.v2 as imageio

            self._writer = imageio.get_writer(
                path,
                fps=fps,
                codec="libx264",
                quality=7,
                macro_block_size=2,
                ffmpeg_log_level="error",
            )

    def add(self, frame: Any) -> None:
        if self._gif is not None:
            self._gif.append(frame.quantize(colors=128))
        else:
            import numpy as np

            self._writer.append_data(np.asarray(frame))

    def close(self) -> None:
        if self._gif is not None:
            self._gif[0].save(
                self.path,
                save_all=True,
                append_images=self._gif[1:],
                duration=round(1000 / self.fps),
                loop=0,
            )
        else:
            self._writer.close()


def _captioned(image: np.ndarray, size: tuple[int, int], top: str, bottom: str) -> Any:
    """The frame with a caption bar above (time, framework, subtask) and below (last event)."""
    from PIL import Image, ImageDraw

    width, height = size
    frame = Image.fromarray(image)
    draw = ImageDraw.Draw(frame, "RGBA")
    font = _font(height)
    line = int(font.size) + 4
    draw.rectangle((0, 0, width, line), fill=(0, 0, 0, 150))
    draw.text((4, 2), _fit(draw, top, font, width - 8), font=font, fill=(255, 255, 255))
    if bottom:
        draw.rectangle((0, height - line, width, height), fill=(0, 0, 0, 150))
        draw.text(
            (4, height - line + 2), _fit(draw, bottom, font, width - 8), font=font, fill="white"
        )
    return frame


@functools.cache
def _font(height: int) -> object:
    from PIL import ImageFont

    return ImageFont.load_default(size=max(9, height // 22))


def _fit(draw: object, text: str, font: object, width: int) -> str:
    """``text`` cut (with an ellipsis) to ``width`` [px]; a binary search over its length."""

    def fits(s: str) -> bool:
        return draw.textlength(s, font=font) <= width  # type: ignore[attr-defined]

    if fits(text):
        return text
    lo, hi = 0, len(text)  # text[:lo] + "..." fits, text[:hi] + "..." does not
    if not fits("..."):
        return ""
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (mid, hi) if fits(text[:mid] + "...") else (lo, mid)
    return text[:lo] + "..."
