"""The autograder, with Gradescope's results format.

::

    ik-grade SUBMISSION.ipynb [MORE.ipynb | FOLDER ...] --source exercises/source \\
        --json results.json --csv grades.csv

(``python -m lecture_lib.grade`` is the same command.) For each submitted notebook:

1. read it (a file that is not notebook JSON is rejected with a clear message and 0 points);
2. tell which exercise it is, from its metadata (``lecture_lib.exercise``) or its file name
   (:mod:`.sources`);
3. execute its code cells in a fresh Jupyter kernel (nbclient), each cell with a timeout,
   continuing after errors, so a syntax error or a crash costs only what depends on it
   (:mod:`.kernel`);
4. in that same kernel, run each task's test code from the instructor source (the visible
   checks and the hidden ones), each with its own timeout; there ``check`` only calls the
   student's function and sends back what it returned (:mod:`lecture_lib.course.harness`);
5. judge those values here, in the grader's process, against the library (so code in the
   submission cannot change how it is judged), and score every task: ``weight`` points,
   half for the visible cases and half for the hidden ones (all of it for the visible cases
   when the source has no hidden tests), in proportion to the cases that pass
   (:mod:`.notebook`, :mod:`.report`).

The instructor sources are ``--source DIR``, or ``./exercises/source`` when the grader runs
at the course root; without them it stops with an error. Every submission runs in its own
worker process and its own kernel (:mod:`.cli`); an endless loop is cut off by the timeouts
and the other submissions are unaffected. The results go to the terminal (a readable
summary), to ``--json`` (Gradescope's ``results.json``: ``score``, ``max_score``,
``tests[]`` with ``name``, ``score``, ``max_score``, ``output``, ``visibility``; for several
submissions, ``{"submissions": [...]}`` of those) and to ``--csv`` (one row per submission,
one column per task).
"""

from .cli import Options, collect, grade_all, main
from .notebook import grade_notebook
from .report import summary, write_csv
from .sources import default_tests, identify, load_tests

__all__ = ["Options", "collect", "default_tests", "grade_all", "grade_notebook", "identify",
           "load_tests", "main", "summary", "write_csv"]
