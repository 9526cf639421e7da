"""The one error of the readers (reader, sweep, isolation, saltation.open)."""


class SaltationFileError(ValueError):
    """The file is not a saltation file this reader understands (wrong type, version or structure), or is damaged."""
