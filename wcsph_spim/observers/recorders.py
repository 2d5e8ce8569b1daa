"""Recorders: what the loop calls at every sample time. A probe recorder samples its probes into a
row of its sink (a CSV); a field recorder writes frames at its own interval. Both name what of them
a checkpoint holds."""

from __future__ import annotations

from ..core import Checkpointed


class ProbeRecorder:
    """Samples every probe and hands the row, in the case's probe order, to a sink (the CSV)."""

    def __init__(self, probes: list, sink, column_order: list[str], time_offset_s: float = 0.0):
        self.probes = probes
        self.sink = sink
        self.time_offset_s = time_offset_s
        produced = [c for p in probes for c in p.columns]
        self._order = [produced.index(c) for c in column_order]
        self.columns = ["time_s"] + column_order
        sink.start(self.columns)

    def checkpointed_parts(self, name: str) -> list:
        """What of this recorder a checkpoint holds: its sink's row count."""
        return [(f"{name}_csv", self.sink)]

    def sample(self, t_s: float, loop) -> None:
        values = []
        for probe in self.probes:
            values.extend(probe.measure(loop.solver, loop))
        self.sink.write([t_s - self.time_offset_s] + [values[i] for i in self._order])


class FieldRecorder(Checkpointed):
    """Writes a frame every `interval_s` of simulated time; `frame(loop)` picks what to write."""

    CHECKPOINT_FIELDS = ('_next',)

    def __init__(self, writer, interval_s: float, time_offset_s: float = 0.0, frame=None):
        self.writer = writer
        self.frame = frame or (lambda loop: loop.solver.state)
        self.interval_s = interval_s
        self.time_offset_s = time_offset_s
        self._next = 0.0

    def checkpointed_parts(self, name: str) -> list:
        """What of this recorder a checkpoint holds: its next frame time, and its writer's frames."""
        return [(name, self), (f"{name}_writer", self.writer)]

    def sample(self, t_s: float, loop) -> None:
        if t_s >= self._next - 1e-12 * max(1.0, t_s):
            self.writer.write_frame(t_s - self.time_offset_s, self.frame(loop))
            self._next += self.interval_s
            while self._next <= t_s:
                self._next += self.interval_s
