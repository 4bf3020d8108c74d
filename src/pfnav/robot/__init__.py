"""The robot in motion: the differential drive, the Navigator, the closed loop."""

from pfnav.robot.drive import DiffDrive, arc, limit, wheels
from pfnav.robot.navigator import Navigator, WheelCommand
from pfnav.robot.simulate import Run, RunOutcome, simulate

__all__ = ["DiffDrive", "Navigator", "Run", "RunOutcome", "WheelCommand", "arc", "limit",
           "simulate", "wheels"]
