"""The skills by subtask type: the one place a new type's skill is registered."""

from __future__ import annotations

from mmrf_cli.core.subtask import Subtask, SubtaskType
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.skills.move_free import MoveFree
from mmrf_cli.skills.move_hold import MoveHold
from mmrf_cli.skills.pick import Pick
from mmrf_cli.skills.place import Place
from mmrf_cli.skills.push import Push
from mmrf_cli.skills.skill import Skill

#: Subtask type -> its skill.
SKILLS: dict[SubtaskType, Skill] = {
    s.type: s for s in (MoveFree(), Pick(), MoveHold(), Place(), Push())
}


def skill_of(subtask: Subtask) -> Skill:
    """The skill of ``subtask``'s type; UnknownNameError for a type without one."""
    try:
        return SKILLS[subtask.type]
    except KeyError:
        raise UnknownNameError(
            "subtask type", str(subtask.type), [t.value for t in SKILLS]
        ) from None
