"""The scenario files a campaign runs: the paper's conditions, the obstacle scenarios, named
suites of them (:data:`SUITES`: ``paper``, ``obstacles``, ``all``, ``push``, ``camera``,
``scale``, ``moving``, ``moving-stress``, ``stress``) and globs (:func:`campaign_scenarios`).
Nothing here runs an episode, so ``mmrf compare --help`` reads the suites without the loop's
imports.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from mmrf_cli.errors import MmrfError, UnknownNameError

#: The paper's experiment (Section IV): two domains x three interference levels.
PAPER_CONDITIONS: tuple[str, ...] = tuple(
    f"{domain}_{level}"
    for domain in ("stack", "rearrange")
    for level in ("slight", "middle", "heavy")
)
#: The project's scenario folder.
SCENARIO_DIR: Path = Path(__file__).resolve().parents[2] / "scenarios"
#: Interference levels, in the order of the table's columns.
LEVELS: tuple[str, ...] = ("none", "slight", "middle", "heavy")
#: The scale scenarios (issue: towers and rearrangements beyond the paper's 4 and 5 blocks).
SCALE_CONDITIONS: tuple[str, ...] = tuple(
    f"scale/{name}"
    for name in ("tower_8", "tower_10", "tower_12", "rearrange_8", "rearrange_12", "rearrange_16")
)
#: The push scenarios (pddl/push_blocks.pddl): a crate pushed into a region at every level, and
#: push together with pick and place.
PUSH_CONDITIONS: tuple[str, ...] = (*(f"push_{level}" for level in LEVELS), "push_and_place_none")
#: The paper's six conditions seen by a camera reading ArUco markers (``sensing.mode: camera``).
CAMERA_CONDITIONS: tuple[str, ...] = tuple(f"camera/{name}" for name in PAPER_CONDITIONS)
#: The stress scenes (``benchmarks/stress_scenes.py`` writes them, seeds 0-3 of each kind)
#: and its two large tasks.
STRESS_CONDITIONS: tuple[str, ...] = (
    *(f"stress/{kind}_{seed}" for kind in ("bin", "crowd", "edge", "near", "pillar")
      for seed in range(4)),
    "stress/edge16",
    "stress/edge16_crowded",
    "stress/tower12_near",
)
#: The moving-obstacle scenarios: people's hands and arms sweeping, reaching, staying; with
#: the two crossing ones.
MOVING_CONDITIONS: tuple[str, ...] = (
    "cross_move",
    "cross_place",
    *(f"moving/{name}" for name in ("sweep", "hand_tower", "toward_hand", "two_arms", "stays")),
)
#: The seeded moving-obstacle scenes (``benchmarks/moving_scenes.py`` writes them, seeds 0-3 of
#: each kind): forearms sweeping and crossing, hands reaching, none stopping short of the robot.
MOVING_STRESS_CONDITIONS: tuple[str, ...] = tuple(
    f"moving_stress/{kind}_{seed}" for kind in ("cross", "reach", "sweep") for seed in range(4)
)
#: The obstacle scenarios: a wall in each domain at every level, and the crossing ones.
OBSTACLE_CONDITIONS: tuple[str, ...] = (
    *(f"{domain}_wall_{level}" for domain in ("stack", "rearrange") for level in LEVELS),
    "cross_move",
    "cross_place",
)


@dataclass(frozen=True)
class Suite:
    """A named set of scenario files in the scenario folder.

    Attributes:
        name: registry key (``mmrf compare --suite``).
        summary: one line for help texts.
        names: the scenarios it must hold (file stems), in order; missing ones are an error.
        globs: file patterns in the folder whose further matches join, sorted, after ``names``.
    """

    name: str
    summary: str
    names: tuple[str, ...]
    globs: tuple[str, ...] = ()

    def files(self, folder: Path = SCENARIO_DIR) -> tuple[Path, ...]:
        """The suite's files in ``folder``, each once.

        Raises:
            MmrfError: some of :attr:`names` are missing (every one named).
        """
        paths = [folder / f"{name}.yaml" for name in self.names]
        missing = [str(p) for p in paths if not p.is_file()]
        if missing:
            raise MmrfError(
                f"the {self.name} suite's scenario files are missing: {', '.join(missing)}"
            )
        for pattern in self.globs:
            paths.extend(p for p in sorted(folder.glob(pattern)) if p.is_file() and p not in paths)
        return tuple(paths)


#: The suites ``mmrf compare --suite`` runs.
SUITES: dict[str, Suite] = {
    s.name: s
    for s in (
        Suite("paper", "the paper's six conditions (Table I)", PAPER_CONDITIONS),
        Suite(
            "obstacles",
            "the obstacle scenarios: *_wall_*.yaml and cross_*.yaml",
            OBSTACLE_CONDITIONS,
            ("*_wall_*.yaml", "cross_*.yaml"),
        ),
        Suite(
            "all",
            "the paper's six conditions and the obstacle scenarios",
            PAPER_CONDITIONS + OBSTACLE_CONDITIONS,
            ("*_wall_*.yaml", "cross_*.yaml"),
        ),
        Suite(
            "push",
            "the push scenarios: push_*.yaml (a crate too large to grasp, pushed)",
            PUSH_CONDITIONS,
            ("push_*.yaml",),
        ),
        Suite(
            "camera",
            "the paper's six conditions seen by a camera: camera/*.yaml",
            CAMERA_CONDITIONS,
            ("camera/*.yaml",),
        ),
        Suite(
            "scale",
            "towers of 8-12 and rearranging 8-16 blocks: scale/*.yaml",
            SCALE_CONDITIONS,
            ("scale/*.yaml",),
        ),
        Suite(
            "moving",
            "people's hands and arms moving through the scene (sweeping, reaching, staying, "
            "two at once): moving/*.yaml and cross_*.yaml",
            MOVING_CONDITIONS,
            ("moving/*.yaml",),
        ),
        Suite(
            "moving-stress",
            "seeded people's arms sweeping, crossing and reaching into the arm's way, none "
            "stopping short of the robot: moving_stress/*.yaml",
            MOVING_STRESS_CONDITIONS,
            ("moving_stress/*.yaml",),
        ),
        Suite(
            "stress",
            "seeded scenes where geometry decides (bins behind walls, pillars, crowds, towers "
            "beside their blocks, regions at the edge of reach): stress/*.yaml",
            STRESS_CONDITIONS,
            ("stress/*.yaml",),
        ),
    )
}
#: The suite run when neither a suite nor globs are given.
DEFAULT_SUITE = "paper"


def paper_scenarios(folder: Path = SCENARIO_DIR) -> tuple[Path, ...]:
    """The six scenario files of the paper's experiment.

    Raises:
        MmrfError: one of them is missing from ``folder``.
    """
    return SUITES["paper"].files(folder)


def campaign_scenarios(
    suites: Sequence[str] = (), patterns: Sequence[str] = (), folder: Path = SCENARIO_DIR
) -> tuple[Path, ...]:
    """The files of the named suites, then those the globs match, in order, each once; the
    default suite when neither is given.

    Raises:
        UnknownNameError: an unknown suite.
        MmrfError: a suite's files are missing, or a glob matches no file.
    """
    if not suites and not patterns:
        suites = (DEFAULT_SUITE,)
    found: list[Path] = []
    for name in suites:
        if name not in SUITES:
            raise UnknownNameError("suite", name, SUITES)
        found.extend(SUITES[name].files(folder))
    found.extend(scenario_files(patterns) if patterns else ())
    unique: dict[Path, Path] = {}
    for path in found:
        unique.setdefault(path.resolve(), path)
    return tuple(unique.values())


def scenario_files(patterns: Sequence[str]) -> tuple[Path, ...]:
    """Files matching the globs, in order, each once.

    Raises:
        MmrfError: a glob matches no file.
    """
    import glob

    found: list[Path] = []
    for pattern in patterns:
        matches = sorted(Path(p) for p in glob.glob(pattern, recursive=True) if Path(p).is_file())
        if not matches:
            raise MmrfError(f"--scenarios {pattern!r} matches no file")
        found.extend(m for m in matches if m not in found)
    return tuple(found)
