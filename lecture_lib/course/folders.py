"""The course's folders: given on the command line, or found in the current folder."""

from __future__ import annotations

from pathlib import Path


def course_folder(given: Path | str | None, default: str, option: str, what: str) -> Path:
    """The folder of notebooks ``given`` (by ``option``), else ``./default``.

    Parameters
    ----------
    given : path or None
        What the command line (or the caller) named; ``None``: look in the current folder.
    default : str
        The folder's place in a course checkout, e.g. ``"exercises/source"``.
    option : str
        The option that names it, for the error message (``"--source"``).
    what : str
        What the folder holds, for the error message (``"instructor notebooks"``).

    Returns
    -------
    Path
        A folder that holds at least one ``*.ipynb``.

    Raises
    ------
    FileNotFoundError
        If the folder is missing or holds no notebook; the message names ``option``.

    Examples
    --------
    >>> course_folder("/nope", "exercises/source", "--source", "instructor notebooks")
    Traceback (most recent call last):
    ...
    FileNotFoundError: --source /nope: no such folder (it should hold the instructor notebooks)
    """
    if given is None:
        folder = Path(default)
        if not folder.is_dir():
            raise FileNotFoundError(
                f"no {what}: there is no ./{default} in {Path.cwd()}; run this at the course "
                f"root, or pass {option} DIR")
    else:
        folder = Path(given)
        if not folder.is_dir():
            raise FileNotFoundError(f"{option} {folder}: no such folder (it should hold the "
                                    f"{what})")
    if not any(folder.glob("*.ipynb")):
        raise FileNotFoundError(f"no {what} (*.ipynb) in {folder}; pass {option} DIR")
    return folder
