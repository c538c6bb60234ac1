"""The instructor's tools, apart from the library and from what students run.

- ``lecture_lib.course.grade``: the autograder (``ik-grade``, Gradescope JSON and CSV);
- ``lecture_lib.course.release``: the student notebooks from the instructor sources
  (``ik-release``), as nbgrader releases them (``markers``: the markers and stubs);
- ``lecture_lib.course.tools``: the exercises for nbgrader and otter-grader
  (``ik-release --nbgrader DIR``, ``--otter DIR``);
- ``lecture_lib.course.slides``: offline reveal.js decks of the notebooks (``ik-slides``);
- ``lecture_lib.course.harness``: what the autograder runs inside a submission's kernel
  (a jailed, unprivileged process that only answers the grader's requests);
- ``lecture_lib.course.references``: the library's own answers, per exercise, that a
  grading kernel loses, and the static check that names them in a student's function.

They need the ``course`` extra (nbformat, nbclient, nbconvert, ...): ``pip install
"ik-course[course]"``. They find the course's folders from their command-line options or
from the current folder (run them at the course root), never from where they are installed.
Importing this package imports none of them.
"""
