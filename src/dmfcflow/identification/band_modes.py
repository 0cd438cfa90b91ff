"""The band's modes, fallbacks and guard rails (config ``robustness.mode``;
docs/uncertainty.md).

* ``calibrated`` (default): the band of :mod:`dmfcflow.identification.band`, where the
  data allow it;
* ``margin``: a stated margin on the nominal model, ``robustness.margin_mV`` or
  ``robustness.margin_pct`` of V_set (a scenario's ``margin_pct > 0`` is this mode for
  that scenario, solved as before on the narrowed band);
* ``none``: the nominal model alone.

A calibrated band falls back to ``margin``, with the reason, where the refits fail or
diverge, where the window holds too few out-of-sample points, or where the band would be
wider than the requirement band itself. "The data do not identify the model"
(``identification_ok: false``) is its own verdict. The label "q % prediction band" is
given only where the coverage was measured on a plant and verified; otherwise the band
is an "engineering margin" (:func:`band_summary`).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from dmfcflow.identification.band import (
    CALIBRATION_COLUMNS,
    CalibrationError,
    CrossFit,
    OperatingWindow,
    calibrate,
    calibration_table,
    coefficient_intervals,
    conformal_quantile,
    cross_fit,
    ensemble_table,
)
from dmfcflow.identification.result import IdentificationError

MODES = ("calibrated", "margin", "none")
#: Share of failed or diverged folds above which the data do not identify the model.
MAX_BAD_FOLD_SHARE = 0.5
#: Out-of-fold over training RMS error above which the data do not identify the model:
#: fitted without an operating point, the model does not predict it (the shipped data:
#: about 1.3).
MAX_OUT_OF_SAMPLE_RATIO = 5.0


def stalled_fit(fit_summary: dict) -> str | None:
    """The sentence of a closed-circuit fit that stalled unconverged in a flat valley
    (fit_summary.json ``fallbacks.closed_circuit``, identification.varpro), or None."""
    return (fit_summary.get("fallbacks") or {}).get("closed_circuit")


def refit_verdict(
    mode_requested: str,
    fit_summary: dict,
    crossfit: CrossFit | None,
    skipped: str | None = None,
    not_identified: str | None = None,
) -> dict:
    """The fit-level facts of the band (``band_refits.json``): whether a calibrated band
    can be built from the refits, whether the data identify the model, and why not.

    ``skipped`` is why the refits did not run (mode margin/none, published coefficients),
    ``not_identified`` why they could not (too few operating points); ``fit_summary``
    the fit's summary (stage ranks).
    """
    reasons, not_ident, warnings = [], [], []
    ident = {}
    cc = (fit_summary.get("stage_ranks") or {}).get("closed_circuit") or {}
    rank, n_par = cc.get("rank"), cc.get("n_parameters")
    ident["closed_circuit_rank"], ident["closed_circuit_parameters"] = rank, n_par
    identification_ok = not_identified is None
    if rank is not None and n_par is not None and rank < n_par:
        identification_ok = False
        not_ident.append(f"the closed-circuit stage has rank {rank} of {n_par} fitted parameters")
    unconverged = stalled_fit(fit_summary)
    if unconverged:  # the fit itself stalled in a flat valley (identification.varpro)
        identification_ok = False
        not_ident.append(f"the closed-circuit fit: {unconverged}")
    on_bound = list(fit_summary.get("parameters_on_bound") or [])
    ident["parameters_on_bound"] = on_bound
    if on_bound:  # not silent: the band is measured, the parameters are not pinned
        warnings.append(
            f"the fit leaves {', '.join(on_bound)} on its bound (the data do not pin "
            f"{'it' if len(on_bound) == 1 else 'them'} down); a calibrated band measures "
            "the out-of-sample error of the model as fitted, which includes that"
        )
    cv = fit_summary.get("cross_validation") or {}
    for kind, what in (("failed_folds", "failed"), ("unconverged_folds", "stalled unconverged")):
        if cv.get(kind):
            warnings.append(
                f"{len(cv[kind])} of {cv['folds']} cross-validation folds of the fit {what} "
                "(fit_summary.json cross_validation): without their operating points the "
                "data pin the model down less"
            )
    if not_identified:
        not_ident.append(not_identified)
    elif skipped:
        reasons.append(skipped)
    calibration_possible = crossfit is not None
    if crossfit is not None:
        n, bad = len(crossfit.folds), crossfit.n_failed
        ident |= {"n_folds": n, "n_bad_folds": bad}
        if bad:
            calibration_possible = False
            kinds = sorted({f["status"] for f in crossfit.folds if f["status"] != "ok"})
            reasons.append(
                f"{bad} of {n} leave-operating-points-out refits {' or '.join(kinds)}, so "
                "the out-of-sample error at their operating points is unknown"
            )
            warnings += crossfit.warnings
        if bad > MAX_BAD_FOLD_SHARE * n:
            identification_ok = False
            not_ident.append(
                "without a few of its operating points the refits fail or their coefficients "
                "run away"
            )
        train_rmse = (fit_summary.get("rmse_V") or {}).get("training")
        oof = crossfit.out_of_fold_rmse_V
        ident |= {"out_of_fold_rmse_V": oof, "training_rmse_V": train_rmse}
        if train_rmse and oof > MAX_OUT_OF_SAMPLE_RATIO * train_rmse:
            identification_ok = False
            not_ident.append(
                f"refitted without an operating point, it predicts it with {1e3 * oof:.3g} "
                f"mV RMS error, {oof / train_rmse:.0f} times its training error "
                f"({1e3 * train_rmse:.3g} mV)"
            )
    if not identification_ok:
        calibration_possible = False
    if not_ident:
        reasons.insert(0, "the data do not identify the model: " + "; ".join(not_ident))
    return {
        "mode_requested": mode_requested,
        "calibration_possible": bool(calibration_possible),
        "identification_ok": bool(identification_ok),
        "reason": "; ".join(reasons) or None,
        "identification": ident,
        "refits": None if crossfit is None else crossfit.facts(),
        "warnings": warnings,
    }


def refit_stage(
    residuals,
    hfr,
    published,
    fitted,
    fit_summary: dict,
    *,
    robustness: dict,
    coefficients: str,
    V_th_V: float,
    max_nfev: int,
    bounds: dict,
):
    """Rule fit_uncertainty: the fold refits (where the mode and the data call for them),
    their calibration table and verdict.

    ``residuals`` is the fit's residual table (role train: the training points as
    fitted; other roles: never-fitted runs). Returns ``(ensemble, intervals,
    calibration, verdict)``: the ensemble and coefficient-interval tables, the
    calibration table (no rows without refits) and :func:`refit_verdict`.
    """

    mode = robustness.get("mode", "calibrated")
    skipped = not_identified = None
    if mode != "calibrated":
        skipped = f"robustness.mode is {mode}: no refits"
    elif coefficients != "fitted":
        skipped = (
            f"model.coefficients is {coefficients}: a band is calibrated for the fitted "
            "coefficients only, so the strategies hold the nominal model (set "
            "robustness.mode: margin for a stated margin)"
        )
    crossfit, table = None, pd.DataFrame(columns=list(CALIBRATION_COLUMNS))
    # a fit that stalled unconverged is not identified (refit_verdict says why): no band
    # can be calibrated on it, so its refits are not run
    if skipped is None and not stalled_fit(fit_summary):
        train = residuals[residuals["role"] == "train"].reset_index(drop=True)
        others = residuals[residuals["role"] != "train"].reset_index(drop=True)
        try:
            crossfit = cross_fit(
                train,
                hfr,
                published,
                fitted,
                folds=int(robustness["cv_folds"]),
                seed=int(robustness["seed"]),
                V_th_V=V_th_V,
                max_nfev=max_nfev,
                n_starts=int(robustness.get("n_starts", 0)),
                max_decades=float(robustness.get("max_decades", 3.0)),
                fixed_factors=fit_summary.get("constant_factors"),
            )
        except IdentificationError as err:
            not_identified = str(err)
        else:
            table = calibration_table(crossfit, others, bounds, int(robustness["seed"]))
    verdict = refit_verdict(mode, fit_summary, crossfit, skipped, not_identified)
    verdict["coefficients"] = coefficients
    members = [] if crossfit is None else crossfit.members
    intervals = coefficient_intervals(fitted, members, float(robustness["confidence"]))
    return ensemble_table(fitted, members), intervals, table, verdict


def margin_V(robustness: dict, V_set_V: float) -> tuple[float, str]:
    """The stated margin (V) and where it comes from (``margin_mV``, else ``margin_pct``)."""
    if robustness.get("margin_mV") is not None:
        mV = float(robustness["margin_mV"])
        return mV / 1e3, f"robustness.margin_mV = {mV:g} mV"
    pct = float(robustness.get("margin_pct", 5.0))
    return pct / 100.0 * V_set_V, f"robustness.margin_pct = {pct:g} % of V_set"


def scenario_band(
    name: str,
    requirement: dict,
    robustness: dict,
    verdict: dict,
    table,
    centre=None,
) -> dict:
    """The band document of scenario ``name`` (``results/fit/band/{scenario}.json``).

    ``requirement``: V_set_V, j_min_A_cm2, j_max_A_cm2, band_pct (margin_pct); ``verdict``:
    :func:`refit_verdict`; ``table``: the calibration table (None without refits);
    ``centre``: the active coefficient set the band is centred on (recorded).
    """
    window = OperatingWindow(
        float(requirement["V_set_V"]),
        float(requirement["band_pct"]),
        float(requirement["j_min_A_cm2"]),
        float(requirement["j_max_A_cm2"]),
        float(robustness.get("window_factor", 2.0)),
    )
    q = float(robustness["confidence"])
    mode = robustness.get("mode", "calibrated")
    doc = {
        "scenario": name,
        "mode_requested": mode,
        "mode_used": mode,
        "fallback_reason": None,
        "confidence": q,
        "identification_ok": verdict["identification_ok"],
        "window": window.to_json(),
        "requirement_half_width_V": window.requirement_half_width_V,
        "calibration": None,
        "margin_V": None,
        "margin_source": None,
        "scenario_margin_pct": float(requirement.get("margin_pct") or 0.0),
        "centre": None if centre is None else centre.as_dict(),
        "warnings": list(verdict.get("warnings", [])),
    }
    own_pct = doc["scenario_margin_pct"]
    if own_pct > 0:  # the scenario's own margin: solved on the narrowed band, as before
        doc |= {
            "mode_used": "margin",
            "margin_V": own_pct / 100.0 * window.V_set_V,
            "margin_source": f"scenarios.{name}.margin_pct = {own_pct:g} (overrides "
            "robustness.mode for this scenario)",
        }
        return _check_margin(doc, window)
    if mode == "calibrated" and verdict.get("coefficients", "fitted") != "fitted":
        # no data-calibrated band for a set that was not fitted: the nominal model
        doc |= {"mode_used": "none", "fallback_reason": verdict["reason"]}
        doc["warnings"].append(verdict["reason"])
        return doc
    if mode == "none":
        return doc
    reason = None
    if mode == "calibrated":
        if not verdict["calibration_possible"] or table is None:
            reason = verdict["reason"] or "no out-of-sample residuals"
        else:
            try:
                cal = calibrate(table, window, q, int(robustness.get("min_operating_points", 8)))
            except CalibrationError as err:
                reason = str(err)
            else:
                doc["calibration"] = cal
                if cal["mean_half_width_V"] > window.requirement_half_width_V:
                    reason = (
                        f"the calibrated band (mean half-width {1e3 * cal['mean_half_width_V']:.1f}"
                        f" mV in the window) is wider than the +-{window.band_pct:g} % "
                        f"requirement band itself ({1e3 * window.requirement_half_width_V:.1f} mV)"
                    )
                else:
                    return doc
    m, source = margin_V(robustness, window.V_set_V)
    doc |= {"mode_used": "margin", "margin_V": m, "margin_source": source}
    if reason:
        doc["fallback_reason"] = reason
        doc["warnings"].append(f"calibrated band not used ({reason}); fallback: {source}")
        _compare_with_residuals(doc, table, window, q)
    return _check_margin(doc, window)


def _compare_with_residuals(doc: dict, table, window: OperatingWindow, q: float) -> None:
    """Where a fallback margin is smaller than the q quantile of whatever out-of-sample
    residuals the window holds, say so (the margin is stated, not measured)."""

    if table is None or not len(table):
        return
    inside = window.contains(table["V_V"], table["j_A_cm2"])
    r = table["residual_V"].to_numpy(float)
    keep = inside & np.isfinite(r)
    if not keep.any():
        return
    quantile = conformal_quantile(np.abs(r[keep]), table["weight"].to_numpy(float)[keep], q)
    doc["out_of_sample_quantile_V"] = quantile
    if quantile > doc["margin_V"]:
        doc["warnings"].append(
            f"the fallback margin ({1e3 * doc['margin_V']:.1f} mV) is smaller than the "
            f"{q:g} quantile of the out-of-sample residuals in the window "
            f"({1e3 * quantile:.1f} mV): expect the plant outside the margin more often"
        )


def _check_margin(doc: dict, window: OperatingWindow) -> dict:
    if doc["margin_V"] >= window.requirement_half_width_V:
        doc["warnings"].append(
            f"the margin ({1e3 * doc['margin_V']:.1f} mV) is at least the requirement "
            f"band's half-width ({1e3 * window.requirement_half_width_V:.1f} mV): no strategy "
            "can hold the band with it"
        )
    return doc


def label(mode_used: str, confidence: float, verified: bool) -> str:
    """What the band may be called: a prediction band only where coverage was verified."""
    if mode_used == "none":
        return "nominal model (no band)"
    if mode_used == "calibrated" and verified:
        return f"{100 * confidence:g} % prediction band"
    return "engineering margin"


def band_summary(
    verdict: dict,
    scenarios: dict[str, dict],
    coverage: dict[str, list[dict]] | None,
    tolerance: float,
) -> dict:
    """``results/fit/band.json``: the band facts of every scenario (docs/output_contract.md).

    ``coverage`` maps a scenario to its coverage rows (None: no plant is configured);
    the band is "verified" where the coverage at its own confidence is at least
    ``confidence - tolerance``.
    """
    mode_requested = verdict["mode_requested"]
    per, warnings, reasons = {}, [], []
    for name, doc in scenarios.items():
        q = doc["confidence"]
        rows = None if coverage is None else coverage.get(name)
        at_q = next((r for r in rows or [] if abs(r["confidence"] - q) < 1e-12), None)
        verified = bool(at_q is not None and at_q["coverage"] >= q - tolerance)
        entry = dict(doc)
        entry["coverage"] = None if at_q is None else at_q | {"verified": verified}
        entry["coverage_other_levels"] = [r for r in rows or [] if r is not at_q]
        entry["label"] = label(doc["mode_used"], q, verified)
        per[name] = entry
        warnings += [f"{name}: {w}" for w in doc["warnings"]]
        if doc["fallback_reason"]:
            reasons.append(f"{name}: {doc['fallback_reason']}")
        if at_q is not None and not verified and doc["mode_used"] == "calibrated":
            warnings.append(
                f"{name}: measured coverage {at_q['coverage']:.3f} on the plant is below "
                f"{q:g} - {tolerance:g}: the band is an engineering margin, not a "
                f"{100 * q:g} % prediction band"
            )
    # a scenario's own margin_pct is its own choice, not a fallback of the requested mode
    own = [e for e in per.values() if not e["scenario_margin_pct"]]
    modes = {e["mode_used"] for e in own}
    if mode_requested == "none" or (own and modes == {"none"}):
        mode_used = "none"
    elif own and modes == {"calibrated"} and mode_requested == "calibrated":
        mode_used = "calibrated"
    else:
        mode_used = "margin"
    confidence = next(iter(per.values()))["confidence"] if per else None
    labels = {e["label"] for e in own}
    top_label = labels.pop() if len(labels) == 1 else "engineering margin"
    if mode_used == "none":
        top_label = label("none", 0.0, False)
    fallback = verdict["reason"] if mode_requested == "calibrated" else None
    if mode_requested == "calibrated" and mode_used != "calibrated" and reasons and not fallback:
        fallback = "; ".join(reasons)
    return {
        "mode_requested": mode_requested,
        "mode_used": mode_used,
        "fallback_reason": fallback,
        "label": top_label,
        "confidence": confidence,
        "identification_ok": verdict["identification_ok"],
        "coverage": None if coverage is None else {n: e["coverage"] for n, e in per.items()},
        "plant": coverage is not None,
        "coverage_tolerance": tolerance,
        "warnings": list(dict.fromkeys(list(verdict.get("warnings", [])) + warnings)),
        "scenarios": per,
        "identification": verdict.get("identification"),
    }
