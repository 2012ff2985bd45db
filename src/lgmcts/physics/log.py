"""MuJoCo's warnings go to Python logging (logger ``lgmcts.physics``), not to a file.

By default MuJoCo prints each warning and appends it to ``MUJOCO_LOG.TXT`` in the current
folder -- a file the user never asked for. :func:`route_mujoco_messages` installs a handler
that sends them to ``logging`` instead; :mod:`lgmcts.physics.model` calls it on import, so
every use of the physics layer is covered. The command line shows warnings on stderr.
"""

from __future__ import annotations

import logging

import mujoco

LOGGER = logging.getLogger("lgmcts.physics")


def _warn(message: str) -> None:
    LOGGER.warning("MuJoCo: %s", message.strip())


def route_mujoco_messages() -> None:
    """Send MuJoCo warnings to the ``lgmcts.physics`` logger (idempotent)."""
    if mujoco.get_mju_user_warning() is not _warn:
        mujoco.set_mju_user_warning(_warn)
