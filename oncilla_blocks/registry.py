"""Entry point of the ``blocks.types`` group: importing the modules registers their blocks."""

from . import plant  # noqa: F401
