"""The one exception family ledlib raises for bad models, files and inputs."""


class LedlibError(ValueError):
    """A model, data file or argument that ledlib cannot use.

    Subclasses ``ValueError`` so callers that already catch bad values keep working.
    The message names what was wrong and where: file, link or entry, field and value.

    Examples
    --------
    >>> try:
    ...     raise LedlibError("link 2: field 'mass': -1.0 kg is negative")
    ... except ValueError as err:
    ...     print(err)
    link 2: field 'mass': -1.0 kg is negative
    """
