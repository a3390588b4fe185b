"""Figures of design studies: the Pareto front of a multi-objective optimisation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .common import save_png, subplots

__all__ = ["plot_pareto"]


def plot_pareto(path: Path, points: Any, front: Any, xlabel: str, ylabel: str) -> Path:
    """PNG of the feasible trials ``points`` (n, 2) and their Pareto front ``front`` (m, 2), in the
    units of the objectives' names."""
    p = np.asarray(points, float).reshape(-1, 2)
    f = np.asarray(front, float).reshape(-1, 2)
    f = f[np.argsort(f[:, 0])]
    fig, ax = subplots(figsize=(6, 4.5))
    ax.scatter(p[:, 0], p[:, 1], s=12, color="0.6", label="feasible trials")
    ax.plot(f[:, 0], f[:, 1], "o-", color="C3", label="Pareto front")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title("Pareto front (both objectives minimised)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    return save_png(fig, path)
