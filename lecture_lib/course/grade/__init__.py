"""The autograder, with Gradescope's results format.

::

    ik-grade SUBMISSION.ipynb [MORE.ipynb | FOLDER ...] --source exercises/source \\
        --json results.json --csv grades.csv [--exercise 03_arm_2d]

(``python -m lecture_lib.grade`` is the same command.) Before any student code runs, the
grader reads the instructor sources' test cells (each only ``check("task", task,
hidden=..., seed=...)`` lines; a task without hidden tests is an error), copies the library
into memory and imports all it needs. For each submitted notebook it then:

1. reads it (a file that is not notebook JSON, or larger than 20 MB, is rejected with a
   clear message and 0 points);
2. tells which exercise it is: the instructor's ``--exercise`` wins; otherwise the
   metadata (``lecture_lib.exercise``) and the file name, which must not disagree
   (:func:`.sources.identity`);
3. runs its code cells in a fresh, isolated kernel (:mod:`.session`,
   :mod:`lecture_lib.course.harness`): its own process, session, uid (when the grader is
   root), folder and HOME, network and mount namespaces where Linux allows them, resource
   limits, and no access to the library's answers to this exercise
   (:mod:`lecture_lib.course.references`); a cell that runs past ``--cell-timeout`` or kills
   the kernel is skipped and the notebook run again, so it costs only what depends on it;
4. draws each task's cases in the grader's process (the hidden ones from a secret drawn at
   start, never from seeds the kernel can read), sends the kernel only their inputs, and
   judges what the student's function returned here, against the library, with the
   feedback ``check()`` gives (:mod:`.notebook`);
5. scores every task: ``weight`` points, half for the visible cases and half for the hidden
   ones, in proportion to the cases that pass; a function that uses the library's own
   answer scores 0 for that task, and the feedback says so (:mod:`.report`).

The instructor sources are ``--source DIR``, or ``./exercises/source`` when the grader runs
at the course root; without them (or with released notebooks in their place) it stops with
an error. Results are written only after every kernel and every process a kernel started
is dead, each file atomically: to the terminal (a readable summary), to ``--json``
(Gradescope's ``results.json``: ``score``, ``max_score``, ``tests[]`` with ``name``,
``score``, ``max_score``, ``output``, ``visibility``; for several submissions,
``{"submissions": [...]}`` of those) and to ``--csv`` (one row per submission, one column
per task). What the isolation does and does not hold is in the README's threat model.
"""

from .cli import Options, collect, grade_all, main
from .notebook import Context, grade_notebook
from .report import summary, write_csv
from .sources import checks_of, identify, identity, load_tests

__all__ = [
           "Context",
           "Options",
           "checks_of",
           "collect",
           "grade_all",
           "grade_notebook",
           "identify",
           "identity",
           "load_tests",
           "main",
           "summary",
           "write_csv",
]
