"""The frames of a recording: a time span of a trial sampled at a frame rate.

Frame ``k`` shows trial time ``start_s + k / fps``, for ``k = 0 … frame_count − 1``, the
last frame being the latest one not after ``end_s``. Each frame shows the trial's recorded
row nearest in time (no interpolation of the data: the 100-Hz rows are drawn as recorded;
a frame rate above the data rate repeats rows).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from rmp_pin.exceptions import ParameterError
from rmp_pin.trial import Trial

#: Highest frame rate accepted [frames/s].
MAX_FPS = 240.0

#: Slack when deciding whether a frame time falls inside the span [s].
_TIME_SLACK_S = 1e-9


@dataclass(frozen=True)
class FrameSpan:
    """A span of trial time and the frame rate it is sampled at.

    Attributes:
        start_s: Trial time of the first frame [s].
        end_s: Latest trial time a frame may show [s], ``>= start_s``.
        fps: Frame rate [frames/s], ``0 < fps <= 240``.
    """

    start_s: float
    end_s: float
    fps: float = 30.0

    def __post_init__(self) -> None:
        for name in ("start_s", "end_s"):
            if not math.isfinite(getattr(self, name)):
                raise ParameterError(name, getattr(self, name), "a finite time [s]", "FrameSpan")
        if not (0.0 < self.fps <= MAX_FPS):
            raise ParameterError("fps", self.fps, f"0 < fps <= {MAX_FPS:g} frames/s", "FrameSpan")
        if self.end_s < self.start_s:
            raise ParameterError(
                "end_s", self.end_s, f">= start_s = {self.start_s:g} s", "FrameSpan"
            )

    @classmethod
    def of_trial(
        cls,
        trial: Trial,
        *,
        start_s: float | None = None,
        end_s: float | None = None,
        fps: float = 30.0,
    ) -> FrameSpan:
        """The span ``[start_s, end_s]`` of ``trial``; ``None`` means the trial's own bound.

        Raises:
            ParameterError: If the span reaches outside the trial's recorded time.
        """
        time_s = trial.timeseries["time_s"].to_numpy(float)
        first_s, last_s = float(time_s[0]), float(time_s[-1])
        start = first_s if start_s is None else float(start_s)
        end = last_s if end_s is None else float(end_s)
        allowed = f"inside the trial's time [{first_s:g}, {last_s:g}] s"
        if not (first_s - _TIME_SLACK_S <= start <= last_s + _TIME_SLACK_S):
            raise ParameterError("start_s", start, allowed, "FrameSpan")
        if not (first_s - _TIME_SLACK_S <= end <= last_s + _TIME_SLACK_S):
            raise ParameterError("end_s", end, allowed, "FrameSpan")
        return cls(start, end, fps)

    @property
    def frame_count(self) -> int:
        """Number of frames, ``floor((end_s − start_s) · fps) + 1``."""
        return math.floor((self.end_s - self.start_s) * self.fps + _TIME_SLACK_S) + 1

    @property
    def duration_s(self) -> float:
        """Time from the first to the last frame [s]."""
        return (self.frame_count - 1) / self.fps

    def times_s(self) -> NDArray[np.float64]:
        """Trial time of each frame [s], shape ``(frame_count,)``."""
        return self.start_s + np.arange(self.frame_count) / self.fps

    def contains(self, time_s: float) -> bool:
        """Whether ``time_s`` lies between the first and the last frame (both included)."""
        return (
            self.start_s - _TIME_SLACK_S
            <= time_s
            <= self.start_s + self.duration_s + _TIME_SLACK_S
        )

    def row_indices(self, trial_time_s: NDArray[np.float64]) -> NDArray[np.intp]:
        """Index of the recorded row nearest to each frame time.

        Args:
            trial_time_s: The trial's strictly increasing ``time_s`` column [s].
        """
        times = self.times_s()
        if len(trial_time_s) == 1:
            return np.zeros(len(times), dtype=np.intp)
        right = np.clip(np.searchsorted(trial_time_s, times), 1, len(trial_time_s) - 1)
        left = right - 1
        nearer_left = (times - trial_time_s[left]) <= (trial_time_s[right] - times)
        return np.where(nearer_left, left, right)
