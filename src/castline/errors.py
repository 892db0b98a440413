"""The one exception type users see: a message naming the file, field and value."""


class CastlineError(Exception):
    """A user-facing error: bad scene input, a missing file, an impossible request.

    The CLI prints ``str(error)`` as one line and exits non-zero; library users
    catch it like any exception.
    """


class SceneError(CastlineError):
    """Invalid scene input, located by file and dotted field path.

    Parameters
    ----------
    source : str
        The scene (or mesh) file the value came from.
    field : str
        Dotted path of the offending key, e.g. ``objects[1].transform[0].scale``.
    message : str
        What is wrong, including the offending value.
    """

    def __init__(self, source, field, message):
        self.source = str(source)
        self.field = field
        self.message = message
        where = f"{self.source}: {field}" if field else self.source
        super().__init__(f"{where}: {message}")
