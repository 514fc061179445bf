"""ugvr's exceptions: every mistake in a file, a scene, an array or an argument raises one of these."""
import contextlib
import re

__all__ = ["Error", "FormatError", "SceneError", "UsageError"]

# The words that start a position in the library's messages ("file: byte 12: ...", "scene.json: key camera: ...").
_POSITION = re.compile(r"^((byte|line|frame|point|cell|tuple|index|row|piece|step|element|node|offset|entry|column) \d|key )")


class Error(ValueError):
    """Bad input to ugvr. ``str(e)`` is the whole message, as ``ugvr`` prints it; the attributes take it apart.

    Attributes:
        file: the file (or, for arrays, the array's name) the problem is in, or None.
        position: where in it ("byte 12", "line 3", "key camera.position", "index 7"), or None.
        problem: what was wrong and what was expected.
    """

    def __init__(self, message, file=None, position=None, problem=None):
        super().__init__(message)
        self.file = file
        self.position = position
        self.problem = problem if problem is not None else message

    @classmethod
    def from_parts(cls, file, position, problem):
        """The error with its message made as the library makes it: "file: position: problem"."""
        text = ": ".join(p for p in (file, position, problem) if p)
        return cls(text, file, position, problem)

    @classmethod
    def from_message(cls, message, has_file=True):
        """The error of a library message, its file, position and problem split off where they are."""
        parts = message.split(": ")
        file = parts.pop(0) if has_file and len(parts) > 1 else None
        position = parts.pop(0) if len(parts) > 1 and _POSITION.match(parts[0]) else None
        return cls(message, file, position, ": ".join(parts))


class FormatError(Error):
    """A mesh, surface or image file, or arrays given as a mesh, that cannot be used (missing, malformed, invalid)."""


class SceneError(Error):
    """A scene (file, JSON or settings) that cannot be used with the mesh."""


class UsageError(Error):
    """An argument out of range or of the wrong kind."""


@contextlib.contextmanager
def translated(kind):
    """Library errors inside the block raised as `kind` (input errors) or UsageError, without the C++ frames."""
    from . import _ugvr  # not at the top: _ugvr imports this module while it starts
    try:
        yield
    except _ugvr.InputError as e:
        raise kind.from_message(str(e)) from None
    except _ugvr.UsageError as e:
        raise UsageError.from_message(str(e), has_file=False) from None
