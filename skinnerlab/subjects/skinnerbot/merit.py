"""Merit and demerit: lower and upper bounds on a conjunction's true reward rate (§2.6, Figure 2).

``M(r, n) = r/n · max(0.2, 1 − 1.175/n)`` and ``D(r, n) = min(1, r/n + (n − r)/(0.7 n²))``, with
``M = 0`` and ``D = 1`` for ``n = 0``. Candidates are ranked by merit, so heavily sampled ones win;
deletion is guarded by demerit, so the model is slow to delete. M(4, 6) = 0.536, M(2, 2) = 0.413.
"""

from __future__ import annotations

__all__ = ["demerit", "merit"]


def merit(r: int, n: int) -> float:
    """The lower bound on the reward rate after ``r`` rewards in ``n`` samples (0 when n = 0)."""
    if n <= 0:
        return 0.0
    confidence = 1.0 - 1.175 / n
    return (r / n) * (confidence if confidence > 0.2 else 0.2)


def demerit(r: int, n: int) -> float:
    """The upper bound on the reward rate after ``r`` rewards in ``n`` samples (1 when n = 0)."""
    if n <= 0:
        return 1.0
    return min(1.0, r / n + (n - r) / (0.7 * n * n))
