"""Output of the mesh excitation: ``mesh.json``, ``mesh.csv``, PNG plots, Harris map, text table.

Engineering units in keys and columns (um, N/um, arcsec, deg); the API stays SI.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..mesh import ARCSEC_PER_RAD, HarrisMap, MeshResult
from .common import format_table, save_png, subplots, write_rows_csv

__all__ = ["ARCSEC_PER_RAD", "mesh_rows", "mesh_table", "plot_xy", "write_harris_outputs", "write_mesh_outputs"]


def mesh_rows(res: MeshResult) -> list[dict[str, Any]]:
    """One row per mesh position (the columns of ``mesh.csv``)."""
    share = res.load_share
    rows = []
    for i in range(res.grid.n_positions):
        row = {
            "pinion_angle_deg": float(np.degrees(res.pinion_angle[i])),
            "mesh_position_mm": float(res.grid.mesh_position[i] * 1e3),
            "mesh_stiffness_N_per_um": float(res.mesh_stiffness[i] * 1e-6),
            "tangent_stiffness_N_per_um": float(res.tangent_stiffness[i] * 1e-6),
            "lte_um": float(res.lte[i] * 1e6),
            "lte_arcsec": float(res.lte_arcsec[i]),
            "nlte_um": float(res.nlte[i] * 1e6),
            "contact_length_mm": float(res.grid.total_length[i] * 1e3),
            "pairs_in_contact": int(res.grid.pairs_in_contact[i]),
        }
        for j in range(share.shape[1]):
            row[f"load_share_pair{j}"] = float(share[i, j])
        rows.append(row)
    return rows


def mesh_table(summary: dict[str, Any], iso: dict[str, Any] | None = None) -> str:
    """Text table of a mesh summary (:meth:`geardyn.mesh.MeshResult.summary`), with the ISO 6336
    stiffness (:meth:`geardyn.mesh.Iso6336Stiffness.to_dict`) for comparison when given."""
    rows = [
        ("contact model", "-", summary["contact_model"], ""),
        ("pinion torque", "N m", summary["torque_Nm"], ""),
        ("positions / slices", "-", summary["positions"], summary["slices"]),
        ("mesh stiffness mean (secant)", "N/um", summary["mesh_stiffness_mean_N_per_um"], ""),
        ("mesh stiffness min / max", "N/um", summary["mesh_stiffness_min_N_per_um"],
         summary["mesh_stiffness_max_N_per_um"]),
        ("mesh stiffness std / peak-to-peak", "N/um", summary["mesh_stiffness_std_N_per_um"],
         summary["mesh_stiffness_pp_N_per_um"]),
        ("loaded TE mean / peak-to-peak", "um", summary["lte_mean_um"], summary["lte_pp_um"]),
        ("loaded TE mean / peak-to-peak", "arcsec", summary["lte_mean_arcsec"], summary["lte_pp_arcsec"]),
        ("unloaded TE peak-to-peak", "um", summary["nlte_pp_um"], ""),
        ("max line load", "N/mm", summary["max_line_load_N_per_mm"], ""),
    ]
    if "body_model" in summary:
        rows.insert(1, ("body model / coupling of the pairs / Hertz", "-", summary["body_model"],
                        f"{summary['foundation_coupling']} / {summary['hertz']}"))
    if iso:
        rows.append(("ISO 6336 c_gamma_alpha * b", "N/um", iso["mesh_stiffness_N_per_um"], ""))
        rows.append(("ratio mean stiffness / ISO 6336", "-",
                     summary["mesh_stiffness_mean_N_per_um"] / iso["mesh_stiffness_N_per_um"], ""))
    table = format_table(rows, ("mesh excitation", "unit", "value", ""))
    reason = summary.get("contact_model_reason")
    return table + (f"\ncontact model: {reason}" if reason else "")


def plot_xy(path: Path, x, ys: dict[str, Any], xlabel: str, ylabel: str, title: str) -> Path:
    """PNG of one or more curves ``ys`` (label -> values) against ``x``."""
    fig, ax = subplots(figsize=(7, 4))
    for label, y in ys.items():
        ax.plot(x, y, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if len(ys) > 1:
        ax.legend()
    return save_png(fig, path)


def _load_map(path: Path, res: MeshResult) -> Path:
    """Load intensity over the pinion flank: roll distance vs face position, colour = N/mm."""
    g = res.grid
    m = g.in_contact
    s = g.pinion_roll[m] * 1e3
    z = np.broadcast_to(g.face[None, None, :], m.shape)[m] * 1e3
    q = res.line_load[m] * 1e-3
    fig, ax = subplots(figsize=(7, 4.5))
    sc = ax.scatter(z, s, c=q, s=8, cmap="viridis", marker="s")
    fig.colorbar(sc, ax=ax, label="line load [N/mm]")
    ax.set_xlabel("face position z [mm]")
    ax.set_ylabel("pinion roll distance [mm]")
    ax.set_title(f"Load intensity over the pinion flank, T1 = {res.torque:g} N m")
    return save_png(fig, path)


def write_mesh_outputs(res: MeshResult, out_dir: Path, extra: dict[str, Any] | None = None) -> list[Path]:
    """Write ``mesh.json``, ``mesh.csv`` and the PNG plots; return the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    doc = res.to_dict()
    if extra:
        doc.update(extra)
    paths = []
    p = out_dir / "mesh.json"
    p.write_text(json.dumps(doc, indent=2))
    paths.append(p)
    paths.append(write_rows_csv(out_dir / "mesh.csv", mesh_rows(res)))
    ang = np.degrees(res.pinion_angle)
    paths.append(plot_xy(out_dir / "tvms.png", ang, {"secant k (dynamic model)": res.mesh_stiffness * 1e-6,
                                                     "tangent dW/d(delta)": res.tangent_stiffness * 1e-6},
                         "pinion angle [deg]", "mesh stiffness [N/um]", "Time-varying mesh stiffness"))
    paths.append(plot_xy(out_dir / "lte.png", ang, {"loaded TE": res.lte_arcsec, "unloaded TE": res.nlte_arcsec},
                         "pinion angle [deg]", "transmission error [arcsec]",
                         f"Transmission error, T1 = {res.torque:g} N m"))
    a, sh = res.tooth_load_share()
    order = np.argsort(a)
    paths.append(plot_xy(out_dir / "load_sharing.png", np.degrees(a[order]), {"one tooth pair": sh[order]},
                         "pinion angle [deg]", "load share [-]", "Load sharing of a tooth pair over its engagement"))
    paths.append(_load_map(out_dir / "load_map.png", res))
    return paths


def write_harris_outputs(hm: HarrisMap, out_dir: Path) -> list[Path]:
    """Write ``harris.csv`` and ``harris.png`` (TE peak-to-peak and mean stiffness vs torque)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = [write_rows_csv(out_dir / "harris.csv", hm.rows())]
    fig, ax = subplots(figsize=(7, 4))
    ax.plot(hm.torque, hm.lte_pp * 1e6, "o-", color="C0")
    ax.set_xlabel("pinion torque [N m]")
    ax.set_ylabel("LTE peak-to-peak [um]", color="C0")
    ax2 = ax.twinx()
    ax2.plot(hm.torque, hm.stiffness_mean * 1e-6, "s--", color="C1")
    ax2.set_ylabel("mean mesh stiffness [N/um]", color="C1")
    ax.set_title("Harris map")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    p = out_dir / "harris.png"
    fig.savefig(p, dpi=120)
    paths.append(p)
    return paths

