"""``python -m lecture_lib.course.grade``: the autograder (see :mod:`lecture_lib.course.grade`)."""

import sys

from .cli import main

sys.exit(main())
