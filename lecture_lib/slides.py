"""``python -m lecture_lib.slides``: offline reveal.js decks of the notebooks (the same as
``ik-slides``).

The tool itself is :mod:`lecture_lib.course.slides`; it needs the ``course`` extra.
"""

import sys

from .course.slides import main

if __name__ == "__main__":
    sys.exit(main())
