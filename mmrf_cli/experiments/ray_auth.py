"""How the driver of a Ray campaign proves itself to a cluster: Ray's token authentication.

Ray 2.61 turns token authentication on for every cluster (``RAY_AUTH_MODE=token`` is its
default; 2.52-2.60 had it off unless that variable said so). A head then starts only with a
token, and every node and driver must present the same one. The driver here finds its token as
every Ray process does: the ``RAY_AUTH_TOKEN`` variable, else the file ``RAY_AUTH_TOKEN_PATH``
names, else ``~/.ray/auth_token`` (where ``ray get-auth-token --generate`` writes it).

This module reads the mode and the token's presence before connecting, so that a missing token
is named before Ray retries, and turns Ray's refusal into a message that says what to do.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from mmrf_cli.errors import MmrfError

#: What to do when the cluster and this driver disagree on the token, in one sentence.
FIX = (
    "run `ray get-auth-token` on the head node and put what it prints in ~/.ray/auth_token on "
    "this machine (or point RAY_AUTH_TOKEN_PATH at a file holding it); a cluster started with "
    "RAY_AUTH_MODE=disabled needs RAY_AUTH_MODE=disabled here too"
)


def token_source() -> str:
    """Where this process's token comes from, in words (the first of Ray's sources that is set)."""
    if os.environ.get("RAY_AUTH_TOKEN"):
        return "the RAY_AUTH_TOKEN variable"
    path = os.environ.get("RAY_AUTH_TOKEN_PATH")
    if path:
        return f"{path} (RAY_AUTH_TOKEN_PATH)"
    return str(Path.home() / ".ray" / "auth_token")


def uses_token(ray: Any) -> bool:
    """Whether this process runs Ray with token authentication (its RAY_AUTH_MODE and default)."""
    try:
        from ray._raylet import AuthenticationMode, get_authentication_mode
    except ImportError:  # a Ray before token authentication existed (2.51 and older)
        return False
    return get_authentication_mode() == AuthenticationMode.TOKEN


def has_token(ray: Any) -> bool:
    """Whether this process has a token to present (False also when RAY_AUTH_TOKEN_PATH names a
    missing or empty file)."""
    try:
        from ray._raylet import AuthenticationTokenLoader
    except ImportError:
        return False
    try:
        return bool(AuthenticationTokenLoader.instance().has_token(ignore_auth_mode=True))
    except ray.exceptions.AuthenticationError:
        return False


def check_driver_token(ray: Any, address: str) -> None:
    """Fails before connecting when this driver uses token authentication and has no token.

    Raises:
        MmrfError: no token in any of Ray's sources (the message names where it looked).
    """
    if uses_token(ray) and not has_token(ray):
        raise MmrfError(
            f"cannot join the Ray cluster at {address}: Ray's token authentication is on "
            f"(RAY_AUTH_MODE={os.environ.get('RAY_AUTH_MODE') or 'token, its default'}) and this "
            f"machine has no token (looked in {token_source()}); {FIX}"
        )


def is_refusal(ray: Any, error: BaseException) -> bool:
    """Whether ``error`` from ``ray.init`` is the cluster refusing this driver's credentials."""
    return isinstance(error, ray.exceptions.AuthenticationError)


def refused(address: str, ray: Any) -> MmrfError:
    """The error for a cluster that refused this driver's token, or its lack of one."""
    presented = (
        f"this driver's token (from {token_source()})"
        if uses_token(ray)
        else "this driver, which has token authentication off (RAY_AUTH_MODE=disabled)"
    )
    return MmrfError(f"the Ray cluster at {address} refused {presented}; {FIX}")


def hint_for(address: str, ray: Any) -> str:
    """What may be wrong when a head answers on its port but Ray cannot connect to it: Ray before
    2.61 reports a token mismatch only as a failed connection."""
    mode = "on" if uses_token(ray) else "off"
    return (
        f"; the head at {address} answers, so if its token authentication differs from this "
        f"driver's ({mode} here, token from {token_source()}): {FIX}"
    )
