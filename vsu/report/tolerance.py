"""``vsu tolerance``: the files of a tolerance study (written together, one transaction: :mod:`vsu.output`).

* ``tolerance_samples.csv``: every sample: index, status, reason, the scattered inputs (their keys, in their
  units), every quantity (k_v at each load, fit coefficients, range, safety factor, Table 1 tensions) and its
  model (width_model, discretisation, the error estimate of k_v at each load);
* ``tolerance_summary.csv``: per quantity: its unit (that of nominal, mean, std, p5 ... max), nominal, mean,
  std, cv_percent, p5, p50, p95, min, max, n, the R^2 of the first-order model, and the model (width_model,
  discretisation; for k_v the nominal's discretisation error estimate and the largest over the samples);
* ``tolerance_sensitivity.csv``: per quantity (its unit) and input (its unit, that of sigma): change per
  standard deviation (in the quantity's unit), and per cent per +1 % of the input;
* ``tolerance.pdf``: one page (the spread of k_v at t_max, range and safety factor; the sensitivities).
"""

from __future__ import annotations

import math
import os
from datetime import datetime
from pathlib import Path

from ..analysis.studies.tolerance import ToleranceResult
from ..output import FolderOutput
from .names import column_unit
from .study_plots import write_tolerance_pdf
from .tables import write_csv
from .writer import report_date

__all__ = ["TOLERANCE_FILES", "model_of",
           "samples_frame", "summary_frame", "sensitivity_frame", "write_tolerance",
           "tolerance_dict", "tolerance_lines"]

TOLERANCE_FILES = ("tolerance_samples.csv", "tolerance_summary.csv", "tolerance_sensitivity.csv",
                   "tolerance.pdf")


def _error_key(quantity: str) -> str:
    """The details key of a k_v quantity's error estimate (``k_at_900N_N_per_m`` ->
    ``stiffness_error_estimate_at_900N_N_per_m``)."""
    return "stiffness_error_estimate_at_" + quantity[len("k_at_"):]


def _finite_max(values) -> float:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    return max(v) if v else math.nan


def model_of(res: ToleranceResult) -> dict:
    """The model the study's numbers come from: the width model and the discretisation of the nominal design,
    the samples per width model, and per k_v quantity the nominal's discretisation error estimate and the
    largest over the samples [N/m]; ``max_stiffness_error_estimate_percent`` the largest relative one [%]
    (NaN on one plain mesh)."""
    nd, det = res.nominal_details, res.details
    models: dict[str, int] = {}
    for m in det.get("width_model", []):
        if m is not None:
            models[m] = models.get(m, 0) + 1
    errors = {}
    rel = []
    for q in res.outputs:
        if q.startswith("k_at_") and _error_key(q) in nd:
            e = det.get(_error_key(q), [])
            errors[q] = {"nominal": nd[_error_key(q)], "max": _finite_max(e)}
            rel += [ei / ki for ei, ki in zip(e, res.outputs[q], strict=True) if ei is not None]
            rel.append(nd[_error_key(q)] / res.nominal_outputs[q])
    return {"width_model": nd.get("width_model", ""), "discretisation": nd.get("discretisation", ""),
            "sample_width_models": models, "stiffness_error_estimate_N_per_m": errors,
            "max_stiffness_error_estimate_percent": 100.0 * _finite_max(rel)}


def samples_frame(res: ToleranceResult):
    import pandas as pd

    d = {"index": range(len(res.status)), "status": res.status, "reason": res.reasons}
    d.update({k: res.inputs[:, j] for j, k in enumerate(res.keys)})
    d.update(res.outputs)
    d.update({k: [math.nan if x is None else x for x in v] if k.endswith("_N_per_m")
              else ["" if x is None else x for x in v] for k, v in res.details.items()})
    return pd.DataFrame(d)


def summary_frame(res: ToleranceResult):
    import pandas as pd

    model = model_of(res)
    errors = model["stiffness_error_estimate_N_per_m"]
    rows = []
    for q, s in res.spreads.items():
        nominal = res.nominal_outputs[q]
        err = errors.get(q, {})
        rows.append({"quantity": q, "unit": column_unit(q), "nominal": nominal, "mean": s.mean, "std": s.std,
                     "cv_percent": 100.0 * s.std / abs(s.mean) if s.mean else math.nan, "p5": s.p5,
                     "p50": s.p50, "p95": s.p95, "min": s.min, "max": s.max, "n": s.n,
                     "first_order_r2": res.r2[q], "width_model": model["width_model"],
                     "discretisation": model["discretisation"],
                     "nominal_error_estimate": err.get("nominal", math.nan),
                     "max_error_estimate": err.get("max", math.nan)})
    return pd.DataFrame(rows)


def sensitivity_frame(res: ToleranceResult):
    import pandas as pd

    rows = [{"quantity": q, "unit": column_unit(q), "input": k, "input_unit": column_unit(k),
             "sigma": t.sigma, "distribution": t.distribution,
             "change_per_sigma": res.sensitivity[q][k].per_sigma,
             "percent_per_percent": res.sensitivity[q][k].percent_per_percent}
            for q in res.spreads for k, t in zip(res.keys, res.tolerances, strict=True)]
    return pd.DataFrame(rows)


def tolerance_lines(res: ToleranceResult) -> list[str]:
    """What the study found, in a few lines (the terminal and the PDF page)."""
    d = res.design
    t_max = max(res.loads_N)
    k_max = f"k_at_{t_max:g}N_N_per_m"
    model = model_of(res)
    err = model["max_stiffness_error_estimate_percent"]
    lines = [f"design {d.name if d else '?'}: {len(res.status)} samples (Latin hypercube, seed {res.seed}), "
             f"{res.failed} failed; {res.seconds:.2f} s on {res.executor}",
             f"width model {model['width_model']}; {model['discretisation']}"
             + (f"; largest error estimate of k_v {err:.2g} %" if math.isfinite(err) else ""),
             "tolerances: " + ", ".join(f"{t.key} sigma {t.sigma:g} ({t.distribution})"
                                        for t in res.tolerances),
             "",
             f"{'quantity':<26} {'nominal':>12} {'mean':>12} {'std':>10} {'cv %':>7} {'p5':>12} {'p95':>12}"]
    shown = [k for k in res.spreads if k.startswith("k_at_")]
    shown += ["fit_a_N_per_m_per_N2", "fit_b_N_per_m_per_N", "fit_c_N_per_m", "range", "min_safety_factor"]
    shown += [k for k in res.spreads if k.startswith("table1_")]
    for q in shown:
        s = res.spreads[q]
        cv = 100.0 * s.std / abs(s.mean) if s.mean else math.nan
        lines.append(f"{q:<26} {res.nominal_outputs[q]:12.6g} {s.mean:12.6g} {s.std:10.4g} {cv:7.3f} "
                     f"{s.p5:12.6g} {s.p95:12.6g}")
    lines += ["", f"sensitivity of {k_max} (% per +1 % of the input): "
              + ", ".join(f"{k} {res.sensitivity[k_max][k].percent_per_percent:+.3f}" for k in res.keys)]
    return lines


def tolerance_dict(res: ToleranceResult) -> dict:
    """``vsu tolerance --json``."""
    return {"design": res.design.name if res.design else None, "samples": len(res.status),
            "failed": res.failed, "seed": res.seed, "seconds": res.seconds, "executor": res.executor,
            "model": model_of(res),
            "tolerances": [{"key": t.key, "sigma": t.sigma, "distribution": t.distribution}
                           for t in res.tolerances],
            "quantities": {q: {"unit": column_unit(q), "nominal": res.nominal_outputs[q], **vars(s),
                               "first_order_r2": res.r2[q],
                               "sensitivity": {k: vars(v) for k, v in res.sensitivity[q].items()}}
                           for q, s in res.spreads.items()}}


def write_tolerance(res: ToleranceResult, out_dir: str | os.PathLike, date: datetime | None = None,
                    pdf: bool = True) -> list[Path]:
    """Write :data:`TOLERANCE_FILES` into ``out_dir``, all or nothing (one transaction,
    :class:`vsu.output.FolderOutput`: other files in the folder are kept); return the paths."""
    names = TOLERANCE_FILES if pdf else TOLERANCE_FILES[:3]
    with FolderOutput(out_dir, names, field="out_dir", owned=TOLERANCE_FILES).transaction() as tmp:
        for name, frame in (("tolerance_samples.csv", samples_frame(res)),
                            ("tolerance_summary.csv", summary_frame(res)),
                            ("tolerance_sensitivity.csv", sensitivity_frame(res))):
            write_csv(frame, tmp / name)
        if pdf:
            t_max = max(res.loads_N)
            shown = [f"k_at_{t_max:g}N_N_per_m", "range", "min_safety_factor"]
            sens = {q: {k: v.percent_per_percent for k, v in res.sensitivity[q].items()} for q in shown}
            write_tolerance_pdf(tmp / "tolerance.pdf", res.outputs, shown, sens, list(res.keys),
                                tolerance_lines(res), report_date() if date is None else date)
    return [Path(out_dir) / name for name in names]
