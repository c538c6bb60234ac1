"""``python -m lecture_lib.grade``: the autograder (the same as ``ik-grade``).

The tool itself is :mod:`lecture_lib.course.grade`; it needs the ``course`` extra.
"""

import sys

from .course.grade import main

if __name__ == "__main__":
    sys.exit(main())
