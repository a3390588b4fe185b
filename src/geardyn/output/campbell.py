"""The Campbell diagram figure (``campbell.png`` of ``geardyn dynamics``).

Takes a :class:`~geardyn.dynamics.CampbellResult` (damped frequencies [Hz] over the pinion
speed [rpm], whirl labels, mesh-order and shaft-speed lines); writes a PNG.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..dynamics import CampbellResult
from .common import save_png, subplots

__all__ = ["plot_campbell"]


def plot_campbell(result: CampbellResult, path: str | Path, title: str = "Campbell diagram",
                  max_hz: float | None = None) -> Path:
    """Write a PNG Campbell diagram: damped frequencies (markers by whirl) and the
    mesh-order / shaft-speed lines. Returns the path.

    Parameters
    ----------
    result : CampbellResult
    path : str or Path
        PNG file to write.
    title : str
    max_hz : float, optional
        Top of the frequency axis [Hz] (default 1.1 times the highest frequency).
    """
    path = Path(path)
    fig, ax = subplots(figsize=(8, 5.5), dpi=120)
    s = result.speeds_rpm
    marker = {"forward": ("^", "tab:red"), "backward": ("v", "tab:blue"), "none": ("o", "0.3")}
    W = np.array(result.whirl, dtype=object)
    for kind, (mk, col) in marker.items():
        mask = W == kind
        if mask.any():
            ss = np.broadcast_to(s[:, None], result.frequencies_hz.shape)[mask]
            ax.plot(ss, result.frequencies_hz[mask], mk, color=col, ms=4, ls="none",
                    label=f"{kind} whirl" if kind != "none" else "no whirl / planar")
    for o, line in zip(result.mesh_orders, result.mesh_lines_hz):
        ax.plot(s, line, "-", lw=1.2, label=f"{o:g}x mesh")
    for name, line in result.shaft_lines_hz.items():
        ax.plot(s, line, "--", lw=0.8, color="0.5")
        ax.annotate(f"1x {name}", (s[-1], line[-1]), fontsize=7, color="0.4")
    top = max_hz if max_hz is not None else float(np.nanmax(result.frequencies_hz)) * 1.1
    ax.set_ylim(0, top)
    ax.set_xlim(s.min(), s.max())
    ax.set_xlabel("pinion speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return save_png(fig, path, dpi=fig.dpi)
