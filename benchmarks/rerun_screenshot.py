"""The README's picture of a run in the Rerun viewer, taken from the viewer itself.

Run: python benchmarks/rerun_screenshot.py [--scenario FILE] [--at SECONDS] [--out PNG]

Runs the scenario (MMRF, model clock) with ``--rerun``, opens the recording in Rerun's own
viewer, headless (its ``--headless`` mode, 1920x1080, driven through
``rerun.experimental.ViewerClient``), moves the time cursor to ``--at`` and saves the viewer's
screenshot. On a machine without a GPU the viewer renders with Mesa's software Vulkan
(Debian's mesa-vulkan-drivers), which this script points it at when it is there.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Mesa's software Vulkan driver, where Debian puts it.
LAVAPIPE = Path("/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
#: Wall time the viewer is given to load the recording, and to draw after the cursor moved [s].
LOAD, DRAW = 8.0, 3.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "stack_heavy.yaml"))
    parser.add_argument("--at", type=float, default=19.0, help="simulated time shown [s]")
    parser.add_argument("--out", default=str(ROOT / "docs" / "media" / "rerun_stack_heavy.png"))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        rrd = Path(tmp) / "run.rrd"
        subprocess.run([sys.executable, "-m", "mmrf_cli.cli", "run", args.scenario, "--clock",
                        "model", "--rerun", str(rrd)], check=True, stdout=subprocess.DEVNULL)
        os.environ.setdefault("XDG_RUNTIME_DIR", tmp)
        if LAVAPIPE.exists():
            os.environ.setdefault("VK_ICD_FILENAMES", str(LAVAPIPE))
        from rerun.experimental import ViewerClient

        viewer = ViewerClient.spawn(
            headless=True, hide_welcome_screen=True,
            executable_path=str(Path(sys.executable).with_name("rerun")),
        )
        try:
            viewer.open(str(rrd))
            time.sleep(LOAD)
            viewer.set_time("sim_time", duration=args.at, play_state="paused")
            time.sleep(DRAW)
            viewer.save_screenshot(str(Path(args.out).resolve()))
        finally:
            viewer.quit()
    print(f"screenshot: {args.out}")


if __name__ == "__main__":
    main()
