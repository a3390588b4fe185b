"""Output files and text tables of the system dynamics (``geardyn modes`` / ``geardyn dynamics``).

* :func:`write_dynamics_outputs`: ``response.json``, ``time_series.csv`` (bearing x/y/z
  displacement [um], velocity [mm/s], acceleration [m/s^2], mesh force [N]), ``mesh_force.csv``
  (normal mesh force, force on the pinion in the global frame, DTE), ``bearing_forces.csv`` (load
  on each bearing by its shaft, x/y/z),
  ``time_traces.png``, ``spectra.png`` (acceleration amplitude spectra with the mesh
  harmonics marked) and ``campbell.png``;
* :func:`write_sweep_outputs`: ``response_vs_speed.csv``, ``response_vs_speed.json`` and
  ``response_vs_speed.png`` (dynamic factor, RMS velocity and peak acceleration per bearing,
  natural frequencies marked as mesh-frequency coincidences);
* :func:`write_forced_response_outputs`: ``forced_response.csv`` (per speed and excitation the
  amplitude ``<name>.<axis>_m`` and phase ``<name>.<axis>_deg`` of every disk and bearing),
  ``forced_response.png`` (Bode plot) and ``response.json`` (the peak of each channel and its speed);
* :func:`write_static_outputs`, :func:`static_table`: ``static.json`` and ``shaft_forces.csv``
  (shear forces and bending moments along each shaft) of ``geardyn static``;
* :func:`modes_document`: the ``geardyn modes --json`` document;
* :func:`modes_table`, :func:`dynamics_table`: readable text tables.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from ..drivetrain import AXES
from ..dynamics import ModalResult
from .common import format_table, save_png, subplots, write_rows_csv

__all__ = ["write_dynamics_outputs", "write_sweep_outputs", "modes_document", "modes_table", "dynamics_table",
           "write_time_series_csv", "write_force_csvs", "campbell_speeds", "write_forced_response_outputs",
           "write_static_outputs", "static_table"]


def modes_document(modal: ModalResult) -> dict[str, Any]:
    """The ``geardyn modes --json`` document: damped modes (``damped_frequencies_Hz`` = ``frequencies_Hz``
    = damped frequencies ``omega_d / 2 pi``, ``damped_natural_frequencies_Hz`` = ``|lambda| / 2 pi``), their
    damping ratios and whirl (with ``whirl_note``: how to read it, and why there is none at 0 rpm),
    plus the undamped natural frequencies and mode kinds."""
    return {"speed_rpm": float(modal.speed_rpm),
            "frequencies_Hz": [float(x) for x in modal.damped_hz],
            "damped_frequencies_Hz": [float(x) for x in modal.damped_hz],
            "damped_natural_frequencies_Hz": [float(x) for x in modal.damped_natural_hz],
            "damping_ratios": [float(x) for x in modal.damping_ratios],
            "whirl": list(modal.whirl),
            "whirl_ratio": [float(x) for x in modal.whirl_ratio],
            "whirl_note": modal.whirl_note,
            "kind": list(modal.kind),
            "natural_frequencies_Hz": [float(x) for x in modal.natural_hz],
            "undamped_kind": list(modal.undamped_kind),
            "k_mesh_N_per_m": float(modal.k_mesh),
            "rigid_body_modes": [dict(r) for r in modal.rigid_body]}


def modes_table(doc: dict[str, Any]) -> str:
    """Text table of a :func:`modes_document`."""
    rows = []
    for i, (f, z, w, k) in enumerate(zip(doc["frequencies_Hz"], doc["damping_ratios"], doc["whirl"],
                                         doc["kind"])):
        rows.append((f"mode {i + 1}", k, f"{f:.2f}", f"{z:.4f}", w))
    head = f"modes at {doc['speed_rpm']:.6g} rpm, mean mesh stiffness {doc['k_mesh_N_per_m'] * 1e-6:.6g} N/um (normal)"
    widths = ("mode", "kind", "frequency [Hz]", "damping ratio", "whirl")
    cells = [widths] + rows
    w = [max(len(str(r[i])) for r in cells) for i in range(5)]
    lines = [head, "  ".join(str(h).ljust(w[i]) for i, h in enumerate(widths)), "-" * (sum(w) + 8)]
    lines += ["  ".join(str(c).ljust(w[i]) for i, c in enumerate(r)) for r in rows]
    if doc.get("rigid_body_modes"):
        lines.append(f"rigid-body modes removed: {len(doc['rigid_body_modes'])} "
                     f"({', '.join(r.get('kind', '?') for r in doc['rigid_body_modes'])})")
    if doc.get("whirl_note"):
        lines.append(f"whirl: {doc['whirl_note']}")
    return "\n".join(lines)


def dynamics_table(result) -> str:
    """Text table of a :class:`geardyn.drivetrain.DynamicsResult`."""
    return format_table(result.summary_rows(), ("dynamic response", "unit", "value", ""))


def write_time_series_csv(path: Path, result) -> Path:
    """Bearing time series: ``t_s``, ``mesh_force_N``, then per bearing and axis the
    displacement [um], velocity [mm/s] and acceleration [m/s^2]."""
    rec = result.record
    cols = {"t_s": rec.t, "mesh_force_N": rec.mesh_force}
    for i, lab in enumerate(result.record_labels):
        if lab.endswith("theta_z") or lab.startswith("dof"):
            continue
        name = lab.replace(".", "_")
        cols[f"{name}_disp_um"] = rec.q[:, i] * 1e6
        cols[f"{name}_vel_mm_s"] = rec.v[:, i] * 1e3
        cols[f"{name}_acc_m_s2"] = rec.a[:, i]
    data = np.column_stack(list(cols.values()))
    np.savetxt(path, data, delimiter=",", header=",".join(cols), comments="", fmt="%.9g")
    return path


def write_force_csvs(out: Path, result) -> list[Path]:
    """``mesh_force.csv`` (``t_s``, ``normal_force_N``, ``Fx_N, Fy_N, Fz_N`` on the pinion,
    ``dte_um``, ``in_contact``) and ``bearing_forces.csv`` (``t_s``, ``<bearing>_F<axis>_N``: the
    load on the bearing by the shaft); sign conventions in ``docs/conventions.md``."""
    fs = result.forces
    t = result.record.t
    p1 = out / "mesh_force.csv"
    cols = {"t_s": t, "normal_force_N": fs["mesh"], "Fx_N": fs["pinion"][:, 0], "Fy_N": fs["pinion"][:, 1],
            "Fz_N": fs["pinion"][:, 2], "dte_um": fs["dte"] * 1e6,
            "in_contact": result.record.in_contact.astype(float)}
    np.savetxt(p1, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="",
               fmt="%.9g")
    p2 = out / "bearing_forces.csv"
    cols = {"t_s": t}
    for b in result.bearings:
        for k, a in enumerate(AXES):
            cols[f"{b}_F{a}_N"] = fs[b][:, k]
    np.savetxt(p2, np.column_stack(list(cols.values())), delimiter=",", header=",".join(cols), comments="",
               fmt="%.9g")
    return [p1, p2]


def _plot_traces(path: Path, result) -> Path:
    rec = result.record
    names = list(result.bearings)
    fig, axs = subplots(len(names) + 1, 1, figsize=(9, 2.0 * (len(names) + 1)), sharex=True)
    t_ms = (rec.t - rec.t[0]) * 1e3
    for ax, b in zip(axs, names):
        for k, a in enumerate(AXES):
            i = result.record_labels.index(f"{b}.{a}")
            ax.plot(t_ms, rec.a[:, i] - rec.a[:, i].mean(), lw=0.9, label=a)
        ax.set_ylabel("acc. [m/s$^2$]")
        ax.set_title(f"bearing {b}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="upper right")
    axs[-1].plot(t_ms, rec.mesh_force * 1e-3, color="k", lw=0.9)
    axs[-1].axhline(result.static_mesh_force * 1e-3, color="0.5", ls="--", lw=0.8, label="static")
    axs[-1].set_ylabel("mesh force [kN]")
    axs[-1].set_xlabel("time [ms]")
    axs[-1].legend(fontsize=7)
    axs[-1].grid(alpha=0.3)
    fig.suptitle(f"steady response at {result.speed_rpm:.6g} rpm (mesh {result.mesh_frequency:.6g} Hz), "
                 f"dynamic factor {result.dynamic_factor:.3f}", fontsize=10)
    return save_png(fig, path, dpi=110)


def _plot_spectra(path: Path, result) -> Path:
    from ..dynamics import amplitude_spectrum

    rec = result.record
    dt = float(result.solver["dt_s"])
    T = 1.0 / result.mesh_frequency
    names = list(result.bearings)
    fig, axs = subplots(len(names), 1, figsize=(9, 2.1 * len(names)), sharex=True)
    axs = np.atleast_1d(axs)
    fmax = min(10.5 * result.mesh_frequency, 0.5 / dt)
    for ax, b in zip(axs, names):
        for k, a in enumerate(AXES):
            i = result.record_labels.index(f"{b}.{a}")
            s = amplitude_spectrum(rec.a[:, i], dt, T)
            keep = (s.frequency > 0) & (s.frequency <= fmax)
            ax.plot(s.frequency[keep], s.amplitude[keep], lw=0.9, label=a)
        for h in range(1, int(fmax / result.mesh_frequency) + 1):
            ax.axvline(h * result.mesh_frequency, color="0.6", ls=":", lw=0.8)
            ax.annotate(f"{h}x", (h * result.mesh_frequency, 0), xycoords=("data", "axes fraction"),
                        fontsize=6, color="0.4", xytext=(2, 2), textcoords="offset points")
        ax.set_ylabel("amplitude [m/s$^2$]")
        ax.set_title(f"acceleration spectrum, bearing {b} (dotted: mesh harmonics)", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="upper right")
    axs[-1].set_xlabel("frequency [Hz]")
    return save_png(fig, path, dpi=110)


def write_dynamics_outputs(result, out_dir: Path, campbell=None) -> list[Path]:
    """Write response.json, time_series.csv, time_traces.png, spectra.png (and campbell.png
    and campbell.json if a :class:`~geardyn.dynamics.modal.CampbellResult` is given)."""
    from .campbell import plot_campbell

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    p = out / "response.json"
    p.write_text(json.dumps(result.to_dict(), indent=2))
    paths.append(p)
    paths.append(write_time_series_csv(out / "time_series.csv", result))
    if result.forces:
        paths += write_force_csvs(out, result)
    paths.append(_plot_traces(out / "time_traces.png", result))
    paths.append(_plot_spectra(out / "spectra.png", result))
    if campbell is not None:
        top = 3.5 * result.mesh_frequency
        paths.append(plot_campbell(campbell, out / "campbell.png", max_hz=top))
        p = out / "campbell.json"
        p.write_text(json.dumps(campbell.to_dict(), indent=1))
        paths.append(p)
    return paths


def write_sweep_outputs(sweep, out_dir: Path) -> list[Path]:
    """Write response_vs_speed.csv/.json/.png of a :class:`geardyn.drivetrain.DynamicsSweep`."""

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [write_rows_csv(out / "response_vs_speed.csv", [dict(r) for r in sweep.rows])]
    p = out / "response_vs_speed.json"
    p.write_text(json.dumps(sweep.to_dict(), indent=1))
    paths.append(p)
    s = sweep.speeds_rpm
    fig, axs = subplots(3, 1, figsize=(8, 9), sharex=True)
    axs[0].plot(s, sweep.column("dynamic_factor"), "k.-", ms=3)
    axs[0].set_ylabel("dynamic factor [-]")
    for b in sweep.bearing_names:
        v = np.array([[r.get(f"{b}_rms_velocity_{a}_mm_s", np.nan) for a in AXES] for r in sweep.rows])
        acc = np.array([[r.get(f"{b}_peak_acceleration_{a}_m_s2", np.nan) for a in AXES] for r in sweep.rows])
        axs[1].plot(s, np.sqrt((v**2).sum(axis=1)), ".-", ms=3, label=b)
        axs[2].plot(s, acc.max(axis=1), ".-", ms=3, label=b)
    axs[1].set_ylabel("RMS velocity |(x,y,z)| [mm/s]")
    axs[2].set_ylabel("peak acceleration max(x,y,z) [m/s$^2$]")
    axs[2].set_xlabel("pinion speed [rpm]")
    z1 = None
    if sweep.rows:
        r0 = sweep.rows[0]
        z1 = r0["mesh_frequency_Hz"] * 60.0 / r0["speed_rpm"]
    for ax in axs:
        ax.grid(alpha=0.3)
        if z1:
            for f in sweep.natural_frequencies_Hz:
                n = f * 60.0 / z1
                if s.min() <= n <= s.max():
                    ax.axvline(n, color="tab:red", ls=":", lw=0.7)
    axs[1].legend(fontsize=7)
    axs[0].set_title("periodic steady state against speed (dotted: f_mesh = natural frequency)", fontsize=9)
    fig.tight_layout()
    p = out / "response_vs_speed.png"
    fig.savefig(p, dpi=110)
    paths.append(p)
    return paths


def campbell_speeds(speed_rpm: float, n: int = 16, within: tuple[float, float] = (0.0, float("inf"))) -> list[float]:
    """Speeds of the Campbell diagram: 0 .. 1.5 x the operating speed, within the range ``within`` [rpm]
    (the speeds every bearing table covers)."""
    top = 1.5 * speed_rpm if speed_rpm > 0 else 3000.0
    lo, hi = max(0.0, within[0]), min(top, within[1])
    return [lo + (hi - lo) * i / (n - 1) for i in range(n)]


def write_forced_response_outputs(result, out_dir: Path, max_plotted: int = 4) -> list[Path]:
    """``forced_response.csv``, ``response.json`` and ``forced_response.png`` of a
    :class:`geardyn.drivetrain.ForcedResponse` (the PNG shows the ``max_plotted`` excitations with the
    largest peaks: amplitude on a log scale and phase against speed, x and y of every disk and bearing)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [write_rows_csv(out / "forced_response.csv", result.rows())]
    p = out / "response.json"
    p.write_text(json.dumps(result.to_dict(), indent=1))
    paths.append(p)
    paths.append(_plot_bode(out / "forced_response.png", result, max_plotted))
    return paths


def _plot_bode(path: Path, result, max_plotted: int) -> Path:
    A = np.where(result.valid[:, :, None], result.amplitude, np.nan)
    order = np.argsort([-np.nanmax(a) if np.isfinite(a).any() else 0.0 for a in A])[:max_plotted]
    fig, axs = subplots(2 * len(order), 1, figsize=(9, 3.2 * len(order)), sharex=True)
    axs = np.atleast_1d(axs)
    s = result.speeds_rpm
    cols = [c for c, ch in enumerate(result.channels) if not ch.endswith(".z")]
    for k, e in enumerate(order):
        ax_a, ax_p = axs[2 * k], axs[2 * k + 1]
        for c in cols:
            ax_a.semilogy(s, A[e, :, c] * 1e6, lw=0.9, label=result.channels[c])
            ax_p.plot(s, np.where(result.valid[e], result.phase_deg[e, :, c], np.nan), lw=0.9)
        ax_a.set_ylabel("amplitude [um]")
        ax_a.set_title(f"excitation {result.excitations[e]}", fontsize=9)
        ax_p.set_ylabel("phase [deg]")
        ax_p.set_ylim(-185, 185)
        for ax in (ax_a, ax_p):
            ax.grid(alpha=0.3)
        ax_a.legend(fontsize=6, ncol=4, loc="upper left")
    axs[-1].set_xlabel("speed [rpm]")
    return save_png(fig, path, dpi=110)


def static_table(result) -> str:
    """Text table of a :class:`geardyn.drivetrain.StaticResult`: reactions and displacements."""
    rows = []
    for name, r in result.reactions.items():
        f = r["force_N"]
        rows.append((f"{name}: reaction Fx / Fy / Fz", "N", f"{f[0]:.6g} / {f[1]:.6g} / {f[2]:.6g}", ""))
    for name, u in result.displacements.items():
        rows.append((f"{name}: displacement x / y / z", "um", f"{u[0] * 1e6:.6g} / {u[1] * 1e6:.6g} / "
                     f"{u[2] * 1e6:.6g}", ""))
    if result.mesh_force is not None:
        rows.append(("normal mesh force", "N", result.mesh_force, ""))
    return format_table(rows, ("static solution", "unit", "value", ""))


def write_static_outputs(result, out_dir: Path) -> list[Path]:
    """``static.json`` and ``shaft_forces.csv`` (per shaft and element end: shear x/y and resultant [N],
    axial force [N], bending moments about x/y and resultant [N m], torque [N m])."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    p = out / "static.json"
    p.write_text(json.dumps(result.to_dict(), indent=1))
    return [p, write_rows_csv(out / "shaft_forces.csv", result.section_rows())]
