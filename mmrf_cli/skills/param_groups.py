"""Which subtasks of a chain share a grasp or a placement (see :mod:`mmrf_cli.skills.binding`)."""

from __future__ import annotations

from collections.abc import Sequence

from mmrf_cli.core.subtask import Subtask
from mmrf_cli.skills.registry import skill_of

#: A shared param: ("grasp" or "placement", index of the subtask that owns it).
ParamKey = tuple[str, int]


def param_groups(chain: Sequence[Subtask]) -> list[tuple[ParamKey | None, ParamKey | None]]:
    """For each subtask, the keys of the grasp and placement it shares with its neighbours.

    A holding episode shares one grasp: the subtask that grasps a block owns it, the subtasks
    holding the block after it use it, and a subtask that starts with the hand empty uses the
    grasp of the next such subtask when that one grasps the same block. A subtask that carries
    its block on shares its placement with a release of the same arguments right after it.
    """
    skills = [skill_of(st) for st in chain]
    out: list[tuple[ParamKey | None, ParamKey | None]] = []
    last_grasp: dict[str, int] = {}
    for i, (st, skill) in enumerate(zip(chain, skills, strict=True)):
        b = st.args[0]
        pkey: ParamKey | None = None
        if not skill.uses_grasp:  # a push: its own placement, no grasp
            out.append((None, ("placement", i) if skill.uses_placement else None))
            continue
        if skill.grasps:
            gkey: ParamKey = ("grasp", i)
            last_grasp[b] = i
        elif not skill.holding:
            nxt = next((j for j in range(i + 1, len(chain)) if not skills[j].holding), None)
            same = nxt is not None and skills[nxt].grasps and chain[nxt].args[0] == b
            gkey = ("grasp", nxt if same and nxt is not None else i)
        else:
            gkey = ("grasp", last_grasp.get(b, -1))
            if skill.holds_after:
                nxt_st = chain[i + 1] if i + 1 < len(chain) else None
                same = nxt_st is not None and skills[i + 1].releases and nxt_st.args == st.args
                pkey = ("placement", i + 1 if same else i)
            else:
                pkey = ("placement", i)
        out.append((gkey, pkey))
    return out
