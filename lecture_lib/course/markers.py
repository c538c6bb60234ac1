"""The text of the exercise notebooks: the solution and hidden-test markers, nbgrader's
stubs, and a notebook's committed JSON."""

from __future__ import annotations

import nbformat

BEGIN_SOLUTION, END_SOLUTION = "BEGIN SOLUTION", "END SOLUTION"
BEGIN_HIDDEN, END_HIDDEN = "BEGIN HIDDEN TESTS", "END HIDDEN TESTS"
#: nbgrader's stubs (``ClearSolutions.code_stub`` and ``text_stub``), line by line
CODE_STUB = ("# YOUR CODE HERE", "raise NotImplementedError()")
MARKDOWN_STUB = ("YOUR ANSWER HERE",)


def is_marker(line: str, marker: str) -> bool:
    """Whether ``line`` is ``marker`` behind any number of ``#`` (as nbgrader reads them)."""
    return line.strip().lstrip("#").strip() == marker


def strip_source(source: str, cell_type: str = "code", where: str = "cell") -> str:
    """The student version of one cell's text.

    Parameters
    ----------
    source : str
        The instructor's cell text.
    cell_type : {"code", "markdown"}
    where : str
        Names the cell in error messages.

    Returns
    -------
    str

    Examples
    --------
    >>> print(strip_source("def f(x):\\n    # BEGIN SOLUTION\\n    return 2 * x\\n"
    ...                    "    # END SOLUTION"))
    def f(x):
        # YOUR CODE HERE
        raise NotImplementedError()
    >>> print(strip_source("check('f', f)\\n# BEGIN HIDDEN TESTS\\ncheck('f', f, hidden=True)\\n"
    ...                    "# END HIDDEN TESTS"))
    check('f', f)
    """
    out, state = [], None
    for number, line in enumerate(source.splitlines(), start=1):
        if state is None:
            if is_marker(line, BEGIN_SOLUTION):
                indent = line[: len(line) - len(line.lstrip())]
                out += [indent + stub for stub in
                        (CODE_STUB if cell_type == "code" else MARKDOWN_STUB)]
                state = END_SOLUTION
            elif is_marker(line, BEGIN_HIDDEN):
                state = END_HIDDEN
            elif is_marker(line, END_SOLUTION) or is_marker(line, END_HIDDEN):
                raise ValueError(f"{where}, line {number}: {line.strip()!r} without its BEGIN")
            else:
                out.append(line)
        elif is_marker(line, state):
            state = None
        elif is_marker(line, BEGIN_SOLUTION) or is_marker(line, BEGIN_HIDDEN):
            raise ValueError(f"{where}, line {number}: {line.strip()!r} inside another block")
    if state is not None:
        raise ValueError(f"{where}: a block is not closed (missing '# {state}')")
    while out and not out[-1].strip():
        out.pop()
    return "\n".join(out)


def to_text(nb: nbformat.NotebookNode) -> str:
    """The notebook as the exact text that is committed (nbformat's JSON, newline at the end)."""
    text = str(nbformat.writes(nb))
    return text if text.endswith("\n") else text + "\n"
