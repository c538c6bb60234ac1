"""``python -m lecture_lib.release``: the student notebooks from the instructor sources
(the same as ``ik-release``).

The tool itself is :mod:`lecture_lib.course.release`; it needs the ``course`` extra.
"""

import sys

from .course.release import main

if __name__ == "__main__":
    sys.exit(main())
