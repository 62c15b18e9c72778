"""Entry point of the ``blocks.types`` group: importing the modules registers their blocks."""

from . import hybrid, neurons, plant  # noqa: F401
