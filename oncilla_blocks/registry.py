"""Entry point of the ``blocks.types`` group: importing the modules registers their blocks."""

from . import neurons, plant  # noqa: F401
