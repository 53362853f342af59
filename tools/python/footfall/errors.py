"""The exceptions footfall raises: every problem with a file, a target, an option or a config."""


class Error(ValueError):
    """Bad input: a file, a target spec, an option or a config footfall cannot use.

    ``str(error)`` is the compiler-style line the command-line tool prints,
    ``path:line:column: error: message [code]`` (line and column left out when 0), so
    editors can jump to it.

    Attributes:
        path: the file the problem is in, exactly as it was given ("" when none).
        line: 1-based line in that file; 0 when the problem is not tied to a position.
        column: 1-based column; 0 likewise.
        code: the stable error code, e.g. ``"bad_number"``, ``"amc.bone_count"``,
            ``"leg_not_found"``, ``"invalid_argument"``, ``"config"``, ``"io"``.
        message: the one-sentence description, without the location.
    """

    def __init__(self, text, *, path="", line=0, column=0, code="internal", message=""):
        super().__init__(text)
        self.path = path
        self.line = line
        self.column = column
        self.code = code
        self.message = message or text


class FileError(Error, OSError):
    """A file that could not be opened or read (code ``"io"``); also an ``OSError``."""


class RunError(Error):
    """``run()`` finished, but some clips failed or were not run (the CLI's exit code 1).

    Location attributes describe the first failure (in clip id order). ``str(error)`` lists
    every failure, one compiler-style line each.

    Attributes:
        manifest: the run's manifest (the parsed ``OUT/manifest.json``), which lists every
            clip, converted or not.
        failures: the compiler-style line of each failed clip.
    """

    def __init__(self, text, *, manifest=None, failures=(), **location):
        super().__init__(text, **location)
        self.manifest = manifest
        self.failures = list(failures)
