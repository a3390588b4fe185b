"""Output of the hunting-tooth cycle and the tolerance study: ``hunting.csv``, ``orders.csv``, their PNGs,
histograms, and the text rows of the load factors.

Engineering units in the columns (deg, um, N/um, N); the API stays SI.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..drivetrain import HuntingResponse
from ..mesh import HuntingResult
from .common import save_png, subplots, write_rows_csv

__all__ = ["hunting_rows", "load_factor_rows", "order_rows", "plot_histograms", "write_hunting_outputs",
           "write_hunting_response"]


def hunting_rows(h: HuntingResult) -> list[dict[str, Any]]:
    """One row per position of the hunting period: pinion angle, LTE, NLTE, stiffness, load per pair."""
    ang = np.degrees(h.pinion_angle)
    lte, nlte = h.curve("lte") * 1e6, h.curve("nlte") * 1e6
    k, kt = h.curve("mesh_stiffness") * 1e-6, h.curve("tangent_stiffness") * 1e-6
    W = h.pair_loads
    n_pos = h.lte.shape[1]
    rows = []
    for i in range(ang.size):
        m = i // n_pos
        row = {"pinion_angle_deg": float(ang[i]), "mesh": int(h.meshes[m]), "lte_um": float(lte[i]),
               "nlte_um": float(nlte[i]), "mesh_stiffness_N_per_um": float(k[i]),
               "tangent_stiffness_N_per_um": float(kt[i])}
        for j in range(W.shape[1]):
            row[f"load_pair{j}_N"] = float(W[i, j])
        for j in range(W.shape[1]):
            row[f"pinion_tooth_pair{j}"] = int(h.pinion_tooth[m, j])
            row[f"wheel_tooth_pair{j}"] = int(h.wheel_tooth[m, j])
        rows.append(row)
    return rows


def order_rows(h: HuntingResult) -> list[dict[str, float]]:
    """``orders.csv``: ``order`` (multiples of the pinion speed) and ``amplitude_um`` (one-sided TE amplitude
    along the line of action) at every harmonic of the hunting period below Nyquist."""
    o, a = h.orders()
    return [{"order": float(x), "amplitude_um": float(y * 1e6)} for x, y in zip(o, a)]


def load_factor_rows(extra: Mapping[str, Any]) -> list[tuple[str, str, Any, Any]]:
    """Text-table rows of the load factors and the misalignment of ``MeshAnalysis.extra()``."""
    rows: list[tuple[str, str, Any, Any]] = []
    if "face_load_factor" in extra:
        f, t = extra["face_load_factor"], extra["transverse_load_factor"]
        rows += [("face load factor K_H_beta worst / mean", "-", f["worst"], f["mean"]),
                 ("transverse load factor worst / mean", "-", t["worst"], t["mean"])]
    mis = extra.get("misalignment", {})
    if mis.get("equivalent_um"):
        rows.append(("equivalent misalignment F_beta_x", "um", mis["equivalent_um"], ""))
    sd = mis.get("system_deflection")
    if sd:
        rows.append(("system deflection: misalignment / iterations", "um", sd["misalignment_um"], sd["iterations"]))
        w = mis.get("without_system_deflection", {}).get("face_load_factor")
        if w:
            rows.append(("K_H_beta without the deflection worst / mean", "-", w["worst"], w["mean"]))
    hu = extra.get("hunting")
    if hu:
        rows += [("hunting period", "meshes", hu["meshes"], ""),
                 ("hunting: loaded TE peak-to-peak", "um / arcsec", hu["lte_pp_um"], hu["lte_pp_arcsec"]),
                 ("hunting: TE mesh order 1 / pinion order 1", "um", hu["amplitudes"]["mesh_order1_um"],
                  hu["amplitudes"]["pinion_shaft_order1_um"])]
    return rows


def _plot_hunting(path: Path, h: HuntingResult) -> Path:
    fig, (ax1, ax2) = subplots(2, 1, figsize=(9, 6), sharex=True)
    rev = h.pinion_angle / (2.0 * np.pi)
    ax1.plot(rev, h.curve("lte") * 1e6, lw=0.7, label="loaded TE")
    ax1.plot(rev, h.curve("nlte") * 1e6, lw=0.7, label="unloaded TE")
    ax1.set_ylabel("TE along the line of action [um]")
    ax1.legend()
    ax1.grid(True, alpha=0.3)
    ax2.plot(rev, h.curve("mesh_stiffness") * 1e-6, lw=0.7)
    ax2.set_ylabel("mesh stiffness [N/um]")
    ax2.set_xlabel("pinion revolutions")
    ax2.grid(True, alpha=0.3)
    ax1.set_title(f"Hunting-tooth cycle: {h.n_meshes} meshes, T1 = {h.torque:g} N m")
    return save_png(fig, path)


def _plot_orders(path: Path, h: HuntingResult) -> Path:
    o, a = h.orders()
    z1 = h.pair.pinion.teeth
    keep = o <= 3.5 * z1
    fig, ax = subplots(figsize=(9, 4))
    ax.vlines(o[keep], 0.0, a[keep] * 1e6, lw=1.0)
    ax.set_xlabel("order of the pinion speed")
    ax.set_ylabel("TE amplitude [um]")
    ax.set_title(f"Loaded TE spectrum over the hunting period (resolution {z1 / h.n_meshes:.4g} orders; mesh order "
                 f"{z1})")
    ax.grid(True, alpha=0.3)
    return save_png(fig, path)


def write_hunting_outputs(h: HuntingResult, out_dir: Path) -> list[Path]:
    """Write ``hunting.csv``, ``orders.csv``, ``hunting.png`` and ``orders.png``; return the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    return [write_rows_csv(out_dir / "hunting.csv", hunting_rows(h)), write_rows_csv(out_dir / "orders.csv", order_rows(h)),
            _plot_hunting(out_dir / "hunting.png", h), _plot_orders(out_dir / "orders.png", h)]


def plot_histograms(path: Path, values: Mapping[str, Sequence[float]], xlabel: str, title: str,
                    bins: int = 20) -> Path:
    """PNG of one histogram per group (``label -> values``) of one quantity, overlaid."""
    fig, ax = subplots(figsize=(7, 4))
    data = {k: np.asarray([v for v in vals if np.isfinite(v)], float) for k, vals in values.items()}
    finite = [d for d in data.values() if d.size]
    edges = np.histogram_bin_edges(np.concatenate(finite), bins=bins) if finite else bins
    for label, d in data.items():
        if d.size:
            ax.hist(d, bins=edges, alpha=0.5, label=f"{label} (n = {d.size})")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("samples")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if len(data) > 1:
        ax.legend()
    return save_png(fig, path)


def write_hunting_response(r: HuntingResponse, out_dir: Path, channels: Sequence[str] | None = None) -> list[Path]:
    """``hunting_response.csv`` (one row per line of the hunting period: order, frequency, kind, mesh force,
    every channel's amplitude) and ``hunting_response.png`` (the mesh force and the bearings' radial
    amplitudes against the order); return the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path = write_rows_csv(out_dir / "hunting_response.csv", r.rows())
    names = list(channels) if channels is not None else [f"{b}.{a}" for b in r.bearings for a in ("x", "y")]
    fig, (ax1, ax2) = subplots(2, 1, figsize=(9, 6), sharex=True)
    ax1.vlines(r.orders, 0.0, np.abs(r.mesh_force), lw=1.0)
    ax1.set_ylabel("dynamic mesh force [N]")
    for c in names:
        ax2.plot(r.orders, r.channel(c) * 1e6, ".", ms=3, label=c)
    ax2.set_yscale("log")
    ax2.set_xlabel("order of the pinion speed")
    ax2.set_ylabel("amplitude [um]")
    ax1.set_title(f"Response to the hunting-cycle excitation at {r.speed_rpm:g} rpm (mean mesh stiffness)")
    if names:
        ax2.legend(fontsize=7, ncol=2)
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    png = out_dir / "hunting_response.png"
    fig.savefig(png, dpi=120)
    return [csv_path, png]

