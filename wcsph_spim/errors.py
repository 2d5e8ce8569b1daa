"""Every error the package raises on purpose, in one place at the bottom of the layers: what a
caller may catch and what the command line turns into an exit code (cli: 2 for a case, option or
checkpoint that cannot be used; 3 for a run stopped by a guard; 130 for a signal)."""

from __future__ import annotations


class CaseError(Exception):
    """A case file or an override that cannot be used; the message is for the user."""


class CheckpointError(CaseError):
    """A checkpoint that cannot be used; the message names the file and what is wrong with it."""


class MeshError(ValueError):
    """A mesh the solid solver cannot use; the message names the element or file."""


class SimulationError(RuntimeError):
    """A run that cannot go on; the message names the cause, time, step and particle."""

    def __init__(self, cause: str, message: str):
        super().__init__(message)
        self.cause = cause


class SolidStepError(RuntimeError):
    """A solid step that cannot be taken (dt above the stable limit, inverted element)."""

    def __init__(self, cause: str, message: str):
        super().__init__(message)
        self.cause = cause


class Interrupted(Exception):
    """The run was asked to stop (SIGINT / SIGTERM); a checkpoint was written first."""


class NoTheory(Exception):
    """The case has no body a theory here describes."""


class WagnerBreakdown(Exception):
    """The deformed surface no longer gives a unique, expanding contact point (E22 / E38)."""
