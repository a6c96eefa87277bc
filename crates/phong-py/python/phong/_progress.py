"""The progress bar of ``phong.batch.render_many``: one line on standard error, redrawn at
most ten times a second."""

from __future__ import annotations

import sys
import time
from typing import Optional, TextIO


class Progress:
    """``render_many: 37/200 [=====>               ] 12.3 frames/s, 2 skipped``."""

    WIDTH = 30

    def __init__(
        self, total: int, skipped: int, enabled: bool, stream: Optional[TextIO] = None
    ) -> None:
        self.total = total
        self.skipped = skipped
        self.done = 0
        self.enabled = enabled
        self.stream = stream if stream is not None else sys.stderr
        self.drawn = -1  # the count last drawn
        self.start = time.monotonic()
        self.last_draw = 0.0
        self._draw(force=True)

    def advance(self, count: int = 1) -> None:
        """``count`` more frames are done."""
        self.done += count
        self._draw(force=self.done >= self.total)

    def _draw(self, force: bool) -> None:
        now = time.monotonic()
        if not self.enabled or (not force and now - self.last_draw < 0.1) or self.drawn == self.done:
            return
        self.last_draw = now
        self.drawn = self.done
        fraction = self.done / self.total if self.total else 1.0
        filled = int(fraction * self.WIDTH)
        bar = "=" * filled + (">" if filled < self.WIDTH else "") + " " * (self.WIDTH - filled - 1)
        rate = self.done / max(now - self.start, 1e-9)
        skipped = f", {self.skipped} skipped" if self.skipped else ""
        self.stream.write(
            f"\rrender_many: {self.done}/{self.total} [{bar[: self.WIDTH]}] {rate:.1f} frames/s{skipped}"
        )
        self.stream.flush()

    def close(self) -> None:
        """Ends the line."""
        if self.enabled:
            self._draw(force=True)
            self.stream.write("\n")
            self.stream.flush()
