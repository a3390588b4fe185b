"""Shared helpers of the output layer: CSV rows, text tables and matplotlib figures without pyplot.

Figures are plain :class:`matplotlib.figure.Figure` objects (no pyplot state machine, no global
backend switch), so writing a PNG works on a machine without a display and leaves no figure open.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

__all__ = ["format_table", "save_png", "subplots", "write_rows_csv"]


def subplots(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float] | None = None,
             dpi: float | None = None, sharex: bool = False):
    """A new figure and its axes, like ``pyplot.subplots`` but without pyplot."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi)
    return fig, fig.subplots(nrows, ncols, sharex=sharex)


def save_png(fig: Any, path: Path, dpi: float = 120) -> Path:
    """Lay out ``fig`` tightly and write it to ``path`` as PNG at ``dpi``; returns ``path``."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    return path


def write_rows_csv(path: Path, rows: list[dict[str, Any]]) -> Path:
    """Write dict rows as CSV (the union of their keys, in order of appearance)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in r.items()})
    return path


def format_table(rows: list[tuple[str, str, Any, Any]], headers: tuple[str, ...]) -> str:
    """Format rows ``(quantity, unit, value1[, value2])`` as an aligned text table."""
    def fmt(v: Any) -> str:
        if v is None or v == "":
            return ""
        if isinstance(v, float):
            return f"{v:.4f}" if abs(v) < 1e5 else f"{v:.4g}"
        return str(v)

    cells = [tuple(fmt(c) if i >= 2 else str(c) for i, c in enumerate(r)) for r in rows]
    widths = [max(len(h), *(len(r[i]) for r in cells)) for i, h in enumerate(headers)]
    line = "  ".join(h.ljust(widths[i]) if i < 2 else h.rjust(widths[i]) for i, h in enumerate(headers))
    out = [line, "-" * len(line)]
    for r in cells:
        out.append("  ".join(c.ljust(widths[i]) if i < 2 else c.rjust(widths[i]) for i, c in enumerate(r)))
    return "\n".join(out)
