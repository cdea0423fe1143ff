"""The thesis's gain search — start, double, halve, keep the best — and a finer bracketing.

Thesis §5.2: "An initial gain was chosen and the model was run to predict the number of
MIIs. [...] The initial gain would then be doubled to see if the predictions would get
better or worse. The initial gain would also be halved [...]. This process of increasing
or decreasing the gain continued until a gain was found that gave the best overall
predictions." :func:`double_halve_search` does exactly that on a log scale, then refines.

Positions are exponents ``k`` on the log scale, ``gain = start · factor**k``.

Phase ``"double_halve"`` (the thesis's rule)
    Evaluate ``k = 0`` (the start), ``k = +1`` (doubled) and ``k = −1`` (halved). If one
    of them strictly beats the start, keep stepping by one factor in that direction
    (the better of the two if both do) while the score strictly improves.

Phase ``"refine"`` (ours: a compass search on the log scale)
    With the step ``s = 1/2, 1/4, 1/8, ...``: try ``k ± s``; move to a strictly better
    one and keep stepping by ``s`` that way while it improves; then halve ``s``.

Stopping rule. The refinement ends after the level whose ratio step ``factor**s`` is at
most ``min_ratio``; the search also ends when ``max_evaluations`` distinct gains have been
evaluated (then ``converged`` is false). At the end of a level the best gain ``g`` scores
at least as well as ``g·factor**±s``, so for an objective that is unimodal in
``log(gain)`` the maximiser lies in ``(g / r, g · r)`` with ``r = factor**s`` =
:attr:`SearchResult.resolution_ratio` <= ``min_ratio``.

Ties keep the current gain (moves need a strict improvement), so on a plateau the search
stays nearest the start, the thesis's gain. Each gain is evaluated once: positions are
dyadic fractions, exact in floating point, and results are cached by position. A gain
outside ``bounds`` is not evaluated and counts as no improvement. A non-finite score (NaN)
is recorded and ranks below every finite score.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import pandas as pd

from rmp_pin.exceptions import ParameterError

#: Columns of :attr:`SearchResult.evaluations`, one row per evaluated gain in order:
#: ``evaluation`` (int, from 0), ``gain`` (float), ``log_step`` (float, the exponent ``k``
#: with ``gain = start · factor**k``), ``phase`` (str: ``"start"``, ``"double_halve"``
#: or ``"refine"``), ``score`` (float).
EVALUATION_COLUMNS = ("evaluation", "gain", "log_step", "phase", "score")


@dataclass(frozen=True)
class SearchResult:
    """Outcome of :func:`double_halve_search`.

    Attributes:
        best_gain: The best evaluated gain (the first one reached, on ties).
        best_score: Its score.
        evaluations: Every evaluated gain, schema :data:`EVALUATION_COLUMNS`.
        converged: False when ``max_evaluations`` stopped the search early.
        resolution_ratio: Ratio step ``r`` of the last completed level [-]: for a
            unimodal objective the maximiser lies in ``(best_gain / r, best_gain · r)``.
    """

    best_gain: float
    best_score: float
    evaluations: pd.DataFrame
    converged: bool
    resolution_ratio: float


class _BudgetSpentError(Exception):
    """Raised inside the search when ``max_evaluations`` distinct gains were evaluated."""


def _rank(score: float) -> float:
    return score if math.isfinite(score) else -math.inf


def _check_search_parameters(
    start: float,
    factor: float,
    min_ratio: float,
    bounds: tuple[float, float],
    max_evaluations: int,
) -> None:
    owner = "double_halve_search"
    low, high = bounds
    if not (math.isfinite(low) and math.isfinite(high) and 0.0 < low < high):
        raise ParameterError("bounds", bounds, "0 < low < high, both finite", owner)
    if not (math.isfinite(start) and low <= start <= high):
        raise ParameterError("start", start, f"a gain within bounds [{low:g}, {high:g}]", owner)
    if not (math.isfinite(factor) and factor > 1.0):
        raise ParameterError("factor", factor, "a finite ratio > 1 (the thesis: 2)", owner)
    if not (math.isfinite(min_ratio) and 1.0 < min_ratio <= factor):
        raise ParameterError(
            "min_ratio", min_ratio, f"1 < min_ratio <= factor ({factor:g})", owner
        )
    if (
        isinstance(max_evaluations, bool)
        or not isinstance(max_evaluations, int)
        or max_evaluations < 3
    ):
        raise ParameterError("max_evaluations", max_evaluations, "an integer >= 3", owner)


def double_halve_search(
    objective: Callable[[float], float],
    start: float,
    *,
    factor: float = 2.0,
    min_ratio: float = 1.05,
    bounds: tuple[float, float] = (1e-3, 1e3),
    max_evaluations: int = 40,
) -> SearchResult:
    """Maximise ``objective(gain)`` the thesis's way (§5.2), then bracket finer.

    Args:
        objective: Score of a gain, higher is better; called once per distinct gain.
        start: First gain (the thesis's COP gain: 0.78).
        factor: Ratio of the coarse steps [-] (the thesis: 2, doubling and halving).
        min_ratio: Stopping rule: refine until the ratio step is at most this [-].
        bounds: ``(low, high)`` gains outside which nothing is evaluated.
        max_evaluations: Budget of distinct evaluations.

    Returns:
        The best gain, its score and the table of every evaluation.

    Raises:
        ParameterError: For a start outside the bounds or invalid search settings.
    """
    _check_search_parameters(start, factor, min_ratio, bounds, max_evaluations)
    low, high = bounds
    rows: list[dict[str, object]] = []
    cache: dict[float, float] = {}

    def gain_at(k: float) -> float:
        return start * factor**k

    def score_at(k: float, phase: str) -> float:
        """The score at position ``k`` (``-inf`` outside the bounds), evaluated once."""
        if k in cache:
            return cache[k]
        gain = gain_at(k)
        if not (low <= gain <= high):
            return -math.inf
        if len(rows) >= max_evaluations:
            raise _BudgetSpentError
        score = float(objective(gain))
        rows.append(
            {"evaluation": len(rows), "gain": gain, "log_step": k, "phase": phase, "score": score}
        )
        cache[k] = score
        return score

    best_k = 0.0
    step = 1.0
    converged = True
    try:
        best = _rank(score_at(0.0, "start"))
        # The thesis's rule: double and halve, keep going the way that improves.
        up = _rank(score_at(1.0, "double_halve"))
        down = _rank(score_at(-1.0, "double_halve"))
        if max(up, down) > best:
            direction = 1.0 if up >= down else -1.0
            best_k, best = direction, max(up, down)
            best_k, best = _walk(score_at, best_k, best, direction, 1.0, "double_halve")
        # Finer bracketing between the neighbours.
        while factor**step > min_ratio:
            step /= 2.0
            for direction in (1.0, -1.0):
                candidate = _rank(score_at(best_k + direction * step, "refine"))
                if candidate > best:
                    best_k, best = _walk(
                        score_at, best_k + direction * step, candidate, direction, step, "refine"
                    )
                    break
    except _BudgetSpentError:
        converged = False
    evaluations = pd.DataFrame(rows, columns=list(EVALUATION_COLUMNS)).astype(
        {"evaluation": int, "gain": float, "log_step": float, "phase": str, "score": float}
    )
    # The current position is always the first-reached maximum of everything evaluated
    # (each gain is compared with it when evaluated), also when the budget ran out mid-walk.
    ranks = evaluations["score"].map(_rank)
    best_row = evaluations.loc[ranks.idxmax()]
    return SearchResult(
        best_gain=float(best_row["gain"]),
        best_score=float(best_row["score"]),
        evaluations=evaluations,
        converged=converged,
        resolution_ratio=factor**step if converged else math.nan,
    )


def _walk(
    score_at: Callable[[float, str], float],
    k: float,
    best: float,
    direction: float,
    step: float,
    phase: str,
) -> tuple[float, float]:
    """From ``k`` (score ``best``), keep stepping while the score strictly improves."""
    while True:
        candidate = _rank(score_at(k + direction * step, phase))
        if candidate <= best:
            return k, best
        k, best = k + direction * step, candidate
