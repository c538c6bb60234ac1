"""Points: a task is worth its weight, half for its visible cases and half for its hidden ones.

One rule for every grader: the kit's own (``ik-grade``), nbgrader (the number a test cell
shows is its partial credit) and otter-grader (a test case per case, each worth its share).
"""

from __future__ import annotations

from collections.abc import Sequence


def part_points(max_points: float, fractions: Sequence[float]) -> float:
    """``max_points`` times the mean share of cases passed, to 2 decimals (0 with no check).

    Examples
    --------
    >>> part_points(1.0, [5 / 8])
    0.62
    >>> part_points(1.0, [])
    0.0
    """
    if not fractions:
        return 0.0
    return round(max_points * sum(fractions) / len(fractions), 2)


def task_points(weight: float, visible: Sequence[float], hidden: Sequence[float],
                has_hidden: bool) -> float:
    """A task's points from the shares of cases its visible and hidden checks passed.

    With hidden checks in its test code, half the weight goes to the visible checks and half
    to the hidden ones; without (a student's notebook), all of it to the visible ones.

    Examples
    --------
    >>> task_points(2.0, [1.0], [0.5], has_hidden=True)
    1.5
    >>> task_points(2.0, [0.5], [], has_hidden=False)
    1.0
    """
    if has_hidden:
        return round(part_points(weight / 2, visible) + part_points(weight / 2, hidden), 2)
    return part_points(weight, visible)


def case_points(weight: float, n_visible: int, n_hidden: int) -> tuple[float, float]:
    """What one visible and one hidden case is worth, so that the cases add up to ``weight``.

    Examples
    --------
    >>> case_points(1.0, 8, 20)
    (0.0625, 0.025)
    """
    return weight / 2 / n_visible, weight / 2 / n_hidden


class Points(float):
    """A task's points as a test cell shows them: a number (what nbgrader reads as partial
    credit) that JupyterLab renders as a sentence.

    Examples
    --------
    >>> p = Points(0.5, weight=1.0, name="fk_2d", with_hidden=False)
    >>> p
    0.5
    >>> print(p._repr_markdown_())
    **0.5 of 1 point** for `fk_2d` on the visible cases (when graded, hidden cases count for half).
    """

    weight: float
    name: str
    with_hidden: bool

    def __new__(cls, value: float, *, weight: float, name: str, with_hidden: bool) -> Points:
        self = super().__new__(cls, value)
        self.weight, self.name, self.with_hidden = weight, name, with_hidden
        return self

    def __repr__(self) -> str:
        return float.__repr__(self)

    def _repr_markdown_(self) -> str:
        unit = "point" if self.weight == 1 else "points"
        where = ("on the visible and the hidden cases" if self.with_hidden
                 else "on the visible cases (when graded, hidden cases count for half)")
        return f"**{self:g} of {self.weight:g} {unit}** for `{self.name}` {where}."
