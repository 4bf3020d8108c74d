"""The robot in motion: the differential drive, the Navigator, the closed loop."""

from pfnav.robot.drive import DiffDrive, arc, limit, wheels
from pfnav.robot.navigator import Navigator, WheelCommand
from pfnav.robot.settings import (
    Approach,
    Control,
    Escape,
    Potential,
    Prediction,
    Safety,
    Settings,
)
from pfnav.robot.simulate import Run, RunOutcome, simulate

__all__ = ["Approach", "Control", "DiffDrive", "Escape", "Navigator", "Potential",
           "Prediction", "Run", "RunOutcome", "Safety", "Settings", "WheelCommand", "arc",
           "limit", "simulate", "wheels"]
