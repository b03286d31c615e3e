"""Progress of long work on a stream (stderr in the CLI), one line rewritten in place."""

from __future__ import annotations

from typing import TextIO

__all__ = ["Progress"]


class Progress:
    """``update(text)`` rewrites the current line; ``done()`` ends it. ``stream=None``: silent.

    As a context manager it ends the line however the block ends, so an error message that
    follows starts on a line of its own.
    """

    def __init__(self, stream: TextIO | None) -> None:
        self.stream = stream
        self._open = False

    def update(self, text: str) -> None:
        """Show ``text`` in place of the previous update."""
        if self.stream is not None:
            print(f"\r{text}", end="", file=self.stream, flush=True)
            self._open = True

    def __enter__(self) -> Progress:
        """Start the progress line."""
        return self

    def __exit__(self, *exc: object) -> None:
        """End the line."""
        self.done()

    def done(self) -> None:
        """End the line (once, and only if something was shown)."""
        if self.stream is not None and self._open:
            print(file=self.stream, flush=True)
            self._open = False
