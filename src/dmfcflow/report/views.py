"""What the HTML reports show: headline numbers and tables, built from the files the
report notebooks read (``summary.json``, a scenario's summary and certification, the
workflow's CSV tables), formatted by :mod:`dmfcflow.report.tables`.

Every ``*_table`` function returns a pandas Styler with units in the headers and the
out-of-band, failed or infeasible rows flagged (see :func:`strategy_flags`); the
``*_headlines`` functions return the Markdown summary a report opens with.
"""

from __future__ import annotations

import math

import pandas as pd

from dmfcflow.model.quantities import OPERATING_POINT
from dmfcflow.report.tables import (
    Column,
    column,
    fmt,
    key_values,
    pretty_unit,
    symbol,
    table,
)

#: statuses of a strategy result that are a result (a Table 2 case is a reference curve)
GOOD_STATUS = ("ok", "case")


def _join(*reasons: str) -> str:
    return "; ".join(r for r in reasons if r)


def _max_abs(*values) -> float:
    """The largest magnitude of ``values`` that are numbers (NaN when none is)."""
    finite = [abs(float(v)) for v in values if v is not None and not pd.isna(v)]
    return max(finite) if finite else math.nan


def _pct(value, digits: int = 3) -> str:
    return f"{fmt(value, digits)} %"


def band_reason(band_pct: float, **max_abs_pct) -> str:
    """``"out of band (model, plant)"``: which of the named largest deviations (%) exceed
    ``band_pct``; "" when none does (a missing one never does)."""
    out = [k for k, v in max_abs_pct.items() if v is not None and not pd.isna(v) and v > band_pct]
    return f"out of band ({', '.join(out)})" if out else ""


def status_reason(status) -> str:
    """``"infeasible"`` etc. for a status that is not a result (ok, case); else ""."""
    return "" if pd.isna(status) or status in GOOD_STATUS else str(status).replace("_", " ")


# --- one scenario ---------------------------------------------------------------------


def strategy_rows(s: dict) -> pd.DataFrame:
    """One row per strategy and algorithm of scenario summary ``s`` (deviations in %)."""
    rows = []
    for strategy, per_alg in s["strategies"].items():
        for algorithm, r in per_alg.items():
            dev, plant = r["deviation_pct"], r.get("plant_deviation_pct") or {}
            rows.append(
                {
                    "strategy": strategy,
                    "algorithm": algorithm,
                    "status": r["status"],
                    "adjustments": r["n_adjustments"],
                    "deviation_min_pct": dev["min"],
                    "deviation_max_pct": dev["max"],
                    "plant_min_pct": plant.get("min"),
                    "plant_max_pct": plant.get("max"),
                    "mean_efficiency_pct": r.get("mean_efficiency_pct"),
                }
            )
    return pd.DataFrame(rows)


def strategy_flags(rows: pd.DataFrame, band_pct: float) -> pd.Series:
    """Why a strategy row is flagged: not a result (infeasible, failed), or its model or
    plant deviation leaves the band; "" for a row within the band."""

    def reason(row) -> str:
        model = _max_abs(row.deviation_min_pct, row.deviation_max_pct)
        plant = _max_abs(row.plant_min_pct, row.plant_max_pct)
        return _join(status_reason(row.status), band_reason(band_pct, model=model, plant=plant))

    return rows.apply(reason, axis=1).astype(str)


def strategy_table(s: dict):
    """The scenario's strategies: status, adjustments, deviation ranges, efficiency."""
    rows = strategy_rows(s)
    columns = {
        "deviation_min_pct": Column("model deviation min", "%"),
        "deviation_max_pct": Column("model deviation max", "%"),
        "plant_min_pct": Column("plant deviation min", "%"),
        "plant_max_pct": Column("plant deviation max", "%"),
    }
    return table(rows, columns, strategy_flags(rows, s["band_pct"]))


def schedule_table(s: dict):
    """Every section of every strategy: its current range and operating point."""
    rows = []
    for strategy, per_alg in s["strategies"].items():
        for algorithm, r in per_alg.items():
            for i, sec in enumerate(r["sections"], 1):
                op = sec.get("operating_point") or {}
                rows.append(
                    {
                        "strategy": strategy,
                        "algorithm": algorithm,
                        "section": i,
                        "j_from": sec["j_start_A_cm2"],
                        "j_to": sec["j_end_A_cm2"],
                        **{k: op.get(k) for k in OPERATING_POINT},
                        "_status": r["status"],
                    }
                )
    frame = pd.DataFrame(rows)
    flags = frame.pop("_status").map(status_reason)
    flags[frame["T_K"].isna()] = "no operating point"
    j = column("j_A_cm2")
    columns = {
        "j_from": Column("j from", j.unit, 4, trim=True),
        "j_to": Column("j to", j.unit, 4, trim=True),
    }
    return table(frame, columns, flags)


def certification_table(cert: dict):
    """Each algorithm against the deterministic grid reference (paper Sec. 3.2)."""
    rows = []
    for algorithm, doc in cert.get("algorithms", {}).items():
        reg, ada = doc.get("regular", {}), doc.get("adaptive", {})
        rows.append(
            {
                "algorithm": algorithm,
                "regular_max_abs_pct": reg.get("max_abs_pct"),
                "regular_reference_pct": reg.get("reference_max_abs_pct"),
                "regular_gap_pct": reg.get("gap_pct_points"),
                "regular_within_tolerance": reg.get("within_tolerance"),
                "adaptive_status": ada.get("status"),
                "adaptive_adjustments": ada.get("n_adjustments"),
                "reference_adjustments": ada.get("reference_n_adjustments"),
                "adaptive_minimal": ada.get("minimal"),
                "adaptive_max_abs_pct": ada.get("max_abs_pct"),
            }
        )
    frame = pd.DataFrame(rows)
    flags = frame.apply(
        lambda r: _join(
            "regular worse than the reference" if r.regular_within_tolerance is False else "",
            status_reason(r.adaptive_status),
            "more adjustments than the reference" if r.adaptive_minimal is False else "",
        ),
        axis=1,
    )
    columns = {
        "regular_max_abs_pct": Column("regular max |dev|", "%"),
        "regular_reference_pct": Column("reference regular max |dev|", "%"),
        "regular_gap_pct": Column("gap to reference", "% points"),
        "adaptive_max_abs_pct": Column("adaptive max |dev|", "%"),
    }
    return table(frame, columns, flags.astype(str))


def mechanism_table(frame: pd.DataFrame):
    """The bench mechanism at the schedule's points (interface methanol, crossover)."""
    keep = [
        "strategy",
        "algorithm",
        "point",
        "j_A_cm2",
        *OPERATING_POINT,
        "V_V",
        "c_interface_mean_mol_L",
        "N_cross_mol_s_cm2",
        "co2_ppm",
        "limited",
    ]
    frame = frame[[c for c in keep if c in frame.columns]]
    flags = frame.get("limited", pd.Series(False, index=frame.index)).map(
        lambda v: "current limited on the bench" if v is True else ""
    )
    columns = {"c_interface_mean_mol_L": Column("c<sub>int</sub> mean", "mol/L")}
    return table(frame, columns, flags)


def scenario_headlines(name: str, s: dict) -> str:
    """The opening summary of a scenario report (Markdown)."""
    band = fmt(s["band_pct"], trim=True)
    lines = [
        f"**{name}**: hold V<sub>set</sub> = {fmt(s['V_set_V'], trim=True)} V within "
        f"±{band} % over j = {fmt(s['j_min_A_cm2'], 4, True)} – "
        f"{fmt(s['j_max_A_cm2'], 4, True)} A/cm² (coefficients: {s['model_coefficients']}).",
        "",
    ]
    for strategy in ("regular", "adaptive"):
        for algorithm, r in s["strategies"].get(strategy, {}).items():
            dev = r["deviation_pct"]
            worst = _max_abs(dev["min"], dev["max"])
            verdict = status_reason(r["status"]) or (
                "within the band" if r.get("within_band") else "outside the band"
            )
            eff = r.get("mean_efficiency_pct")
            lines.append(
                f"- {strategy} ({algorithm}): max |deviation| {_pct(worst)}, "
                f"{r['n_adjustments']} adjustment(s), {verdict}"
                + (f", mean efficiency {_pct(eff)}" if eff is not None else "")
            )
    cert = s.get("certification", {})
    met = cert.get("all_targets_met")
    lines.append(
        f"- certification against the grid reference: "
        f"{'all targets met' if met else 'targets NOT met' if met is False else 'not run'}"
    )
    return "\n".join(lines)


# --- the campaign ---------------------------------------------------------------------


def data_table(data: dict):
    """What the run was made from (summary.json ``data``)."""
    runs = data.get("runs_per_purpose") or {}
    items = [
        ("source", data.get("source"), ""),
        ("raw data folder", data.get("raw_dir"), ""),
        ("polarization points", data.get("n_points"), ""),
        *((f"runs: {purpose}", n, "") for purpose, n in runs.items()),
        ("raw data SHA-256", data.get("raw_data_sha256"), ""),
        ("bench generator version", data.get("bench_generator_version"), ""),
        ("bench parameters SHA-256", data.get("bench_parameters_sha256"), ""),
    ]
    return key_values([i for i in items if i[1] is not None])


def design_table(doc: dict):
    """The main-effects design: levels and runs per level of each factor (paper Table 1)."""
    rows, flags = [], []
    for factor, b in doc["balance"].items():
        counts = sorted(b["runs_per_level"].items(), key=lambda kv: float(kv[0]))
        per_level = {n for _, n in counts}
        rows.append(
            {
                "factor": factor,
                "unit": pretty_unit(column(factor).unit),
                "levels": ", ".join(fmt(float(level), 4, True) for level, _ in counts),
                "runs per level": (
                    f"{per_level.pop()} each"
                    if len(per_level) == 1
                    else ", ".join(str(n) for _, n in counts)
                ),
            }
        )
        flags.append(
            "one level: effect not estimated"
            if b.get("constant")
            else ""
            if b.get("balanced")
            else "unbalanced"
        )
    frame = pd.DataFrame(rows)
    return table(frame, {"factor": Column("factor", symbols=True)}, pd.Series(flags, dtype=str))


def main_effects_table(frame: pd.DataFrame):
    """Mean voltage per factor level at each reference j (sensitivity/response_table.csv)."""
    levels = sorted(c for c in frame.columns if c.startswith("V_level_"))
    rows = frame[["j_ref_A_cm2", "factor", *levels, "delta_V", "trend_V", "direction"]].copy()
    for end in ("max", "min"):  # a level of the row's factor, in that factor's unit
        rows["V highest at" if end == "max" else "V lowest at"] = [
            f"{fmt(v, 4, True)} {pretty_unit(column(f).unit)}"
            for v, f in zip(frame[f"level_of_{end}"], frame["factor"], strict=True)
        ]
    rows["rank"], rows["missing_runs"] = frame["rank"], frame["n_missing"]
    columns = {
        "j_ref_A_cm2": Column("j<sub>ref</sub>", "A/cm2", 4, trim=True),
        "factor": Column("factor", symbols=True),
        **{c: Column(f"V, level {c.split('_')[2]}", "V") for c in levels},
        "delta_V": Column("ΔV (max − min)", "V"),
        "trend_V": Column("trend (last − first level)", "V"),
        "missing_runs": Column("missing runs"),
    }
    return table(rows, columns)


def anova_table(frame: pd.DataFrame):
    """One-way-per-factor ANOVA of the design voltages at each reference j (Sec. 2.3)."""
    columns = {
        "j_ref_A_cm2": Column("j<sub>ref</sub>", "A/cm2", 4, trim=True),
        "source": Column("source", symbols=True),
        "df": Column("degrees of freedom"),
        "sum_sq_V2": Column("sum of squares", "V2"),
        "mean_sq_V2": Column("mean square", "V2"),
        "p_value": Column("p"),
        "share_pct": Column("share of the total sum of squares", "%"),
    }
    return table(frame, columns)


def fit_table(fit: dict):
    """Quality of the identified model (summary.json ``fit``)."""
    return key_values(
        [
            ("RMSE, training runs", fit.get("rmse_training_mV"), "mV"),
            ("RMSE, cross-validation", fit.get("rmse_cross_validation_mV"), "mV"),
            ("RMSE, held-out validation runs", fit.get("rmse_validation_mV"), "mV"),
            ("condition number (fitted parametrisation)", fit.get("condition_number"), ""),
            ("crossover RMSE", fit.get("crossover_rmse_mol_s_cm2"), "mol/(s cm2)"),
            ("crossover relative RMSE", fit.get("crossover_relative_rmse"), "fraction"),
        ]
    )


def coefficient_table(frame: pd.DataFrame):
    """The coefficients of paper eq. 1 with standard error, relative error and unit."""
    rows = frame.copy()
    rel = rows["std_error"].abs() / rows["value"].abs()
    text = pd.DataFrame(
        {
            "coefficient": rows["name"].map(symbol),
            "value": [fmt(v, 4) for v in rows["value"]],
            "standard error": [fmt(v, 2) for v in rows["std_error"]],
            "relative standard error (%)": [fmt(100 * v, 2) for v in rel],
            "unit": [pretty_unit(u) or "1" for u in rows["unit"]],
            "stage": rows["stage"],
            "status": rows["status"],
        }
    )
    return table(text)


def _number_or_text(value):
    """A cell of the paper comparison: a float where the text is one number, else the text
    with "to" for a range (no "…", which would read as a cut-off cell)."""
    if not isinstance(value, str):
        return value
    for number in (int, float):
        try:
            return number(value)
        except ValueError:
            pass
    return value.replace(" … ", " to ").replace("…", " to ")


def comparison_table(frame: pd.DataFrame):
    """The paper's numbers beside this run's; a claim that does not hold, and a voltage
    below 0 (outside the model's validity), are flagged."""
    frame = frame.reset_index() if "quantity" not in frame.columns else frame
    notes = frame["note"].fillna("").astype(str)
    ours = frame["this_run"].map(_number_or_text)
    negative = (frame["unit"] == "V") & ours.map(lambda v: isinstance(v, int | float) and v < 0)
    flags = pd.Series(
        [
            _join(
                "does not hold" if note.startswith("does not hold") else "",
                "V < 0: outside the model's validity" if neg else "",
            )
            for note, neg in zip(notes, negative, strict=True)
        ],
        index=frame.index,
    )
    text = frame.assign(
        paper=frame["paper"].map(_number_or_text),
        this_run=ours,
        unit=frame["unit"].fillna("").map(pretty_unit),
        note=notes,
    )
    columns = {
        "quantity": Column("quantity"),
        "paper": Column("paper", digits=4, trim=True),
        "this_run": Column("this run", digits=4),
    }
    return table(text, columns, flags)


def paper_points_table(frame: pd.DataFrame):
    """The paper's stated points and the printed coefficients' prediction there."""
    keep = ["point", "source", *OPERATING_POINT, "j_A_cm2", "reported_V_V"]
    keep += ["reported_min_V", "reported_max_V", "predicted_V_V"]
    frame = frame.reset_index() if "point" not in frame.columns else frame
    flags = frame["within_reported"].map(
        lambda v: "" if v is True or v == "True" else "outside the reported voltage"
    )
    columns = {
        "reported_V_V": Column("reported V", "V", 4, trim=True),
        "reported_min_V": Column("reported min", "V", 4, trim=True),
        "reported_max_V": Column("reported max", "V", 4, trim=True),
        "predicted_V_V": Column("predicted V", "V"),
    }
    return table(frame[keep], columns, flags)


def summary_strategy_table(frame: pd.DataFrame, bands: dict[str, float]):
    """Every scenario's strategies (strategy/summary.csv); ``bands`` = band (%) per scenario."""
    keep = ["scenario", "strategy", "algorithm", "status", "n_adjustments"]
    keep += ["deviation_max_abs_pct", "plant_max_abs_pct", "reference_max_abs_pct"]
    keep += ["infeasible_at_j_A_cm2"]
    frame = frame[[c for c in keep if c in frame.columns]].copy()
    frame.insert(1, "band_pct", frame["scenario"].map(bands))
    flags = frame.apply(
        lambda r: _join(
            status_reason(r.status),
            band_reason(
                r.band_pct, model=r.deviation_max_abs_pct, plant=r.get("plant_max_abs_pct")
            ),
        ),
        axis=1,
    )
    columns = {
        "band_pct": Column("band ±", "%", trim=True),
        "n_adjustments": Column("adjustments"),
        "deviation_max_abs_pct": Column("model max |dev|", "%"),
        "plant_max_abs_pct": Column("plant max |dev|", "%"),
        "reference_max_abs_pct": Column("reference max |dev|", "%"),
        "infeasible_at_j_A_cm2": Column("infeasible at j", "A/cm2", 4, trim=True),
    }
    return table(frame, columns, flags.astype(str))


def response_table(frame: pd.DataFrame):
    """The step experiments: voltage step, noise, response times; unresolved flagged."""
    keep = ["step_id", "description", "dV_V", "noise_V", "resolved", "settled"]
    keep += ["t63_s", "t90_s", "delay_fit_s", "tau_fit_s", "rmse_fit_V"]
    frame = frame[[c for c in keep if c in frame.columns]]
    flags = frame.apply(
        lambda r: _join(
            "" if r.get("resolved", True) else "step not resolved",
            "" if r.get("settled", True) else "not settled",
        ),
        axis=1,
    )
    columns = {
        "dV_V": Column("ΔV", "V"),
        "noise_V": Column("noise", "V"),
        "t63_s": Column("t<sub>63</sub>", "s"),
        "t90_s": Column("t<sub>90</sub>", "s"),
        "delay_fit_s": Column("fitted delay", "s"),
        "tau_fit_s": Column("fitted τ", "s"),
        "rmse_fit_V": Column("fit RMSE", "V"),
    }
    return table(frame, columns, flags.astype(str))


def campaign_headlines(doc: dict, strategies: pd.DataFrame) -> str:
    """The opening summary of the campaign report (Markdown) from summary.json and the
    strategy table."""
    data, deg, fit = doc["data"], doc["degradation"], doc["fit"]
    runs = sum((data.get("runs_per_purpose") or {}).values())
    lines = [
        f"- **data**: {data.get('n_points')} polarization points from {runs} runs "
        f"({data.get('source')})"
    ]
    if deg.get("rate_mV_h") is not None:
        truth = ""
        if deg.get("true_rate_mV_h") is not None:
            truth = (
                f" (bench truth {fmt(deg['true_rate_mV_h'], trim=True)} mV/h, "
                f"error {_pct(100 * deg['relative_error'], 2)})"
            )
        lines.append(
            f"- **degradation**: the voltage falls by {fmt(deg['rate_mV_h'])} ± "
            f"{fmt(deg['rate_std_error_mV_h'], 2)} mV/h{truth}"
        )
    else:
        lines.append(f"- **degradation**: {deg.get('note', 'not estimated')}")
    rmse = [
        f"{what} {fmt(fit[key])} mV"
        for what, key in (
            ("training", "rmse_training_mV"),
            ("cross-validation", "rmse_cross_validation_mV"),
            ("validation runs", "rmse_validation_mV"),
        )
        if fit.get(key) is not None
    ]
    lines.append(f"- **model fit (RMSE)**: {', '.join(rmse)}")
    lines += _scenario_headlines(doc, strategies)
    comparison = doc.get("paper_comparison", [])
    failing = [r for r in comparison if str(r.get("note") or "").startswith("does not hold")]
    lines.append(
        f"- **paper vs this run**: {len(comparison)} numbers compared; "
        + (
            f"{len(failing)} claim(s) do not hold here (flagged below)"
            if failing
            else "every claim compared holds here"
        )
    )
    if doc.get("skipped"):
        lines.append(f"- **skipped stages**: {', '.join(doc['skipped'])} (see below)")
    return "\n".join(lines)


def _scenario_headlines(doc: dict, strategies: pd.DataFrame) -> list[str]:
    """One line per scenario: the regular optimum and the best adaptive result (an "ok"
    one if there is) against the scenario's band."""
    lines = []
    for name, s in doc["scenarios"].items():
        mine = strategies[strategies.scenario == name]
        regular = mine[mine.strategy == "regular"].dropna(subset=["deviation_max_abs_pct"])
        adaptive = mine[mine.strategy == "adaptive"].dropna(subset=["deviation_max_abs_pct"])
        parts = [f"band ±{fmt(s['band_pct'], trim=True)} %"]
        if not regular.empty:
            parts.append(f"regular max |dev| {_pct(regular.deviation_max_abs_pct.min())}")
        if adaptive.empty:
            parts.append("adaptive: no result (flagged below)")
        else:
            ranked = adaptive.assign(_bad=adaptive.status != "ok")
            best = ranked.sort_values(["_bad", "deviation_max_abs_pct"]).iloc[0]
            text = (
                f"adaptive ({best.algorithm}) {_pct(best.deviation_max_abs_pct)} with "
                f"{int(best.n_adjustments)} adjustment(s)"
            )
            if best.status != "ok":
                text += f", {status_reason(best.status)}"
                if not pd.isna(best.get("infeasible_at_j_A_cm2")):
                    text += f" from j = {fmt(best.infeasible_at_j_A_cm2, 4, True)} A/cm²"
                text += " (flagged below)"
            parts.append(text)
        lines.append(f"- **{name}**: " + "; ".join(parts))
    return lines
