"""vsu sweep: the sample, one-by-one equality, executors (processes, Dask) giving identical results, resuming
an interrupted sweep from its journal, the files written as one folder transaction, failing designs as
rows, the Pareto front."""

import json

import numpy as np
import pytest
from cli_helpers import completed

from vsu.analysis.flexure.characterise import characterise
from vsu.analysis.flexure.law import paper_law
from vsu.analysis.studies import executor as executor_module
from vsu.analysis.studies.executor import chunk_bounds, open_executor
from vsu.analysis.studies.metrics import variant_metrics
from vsu.analysis.studies.parameters import apply_parameters
from vsu.analysis.studies.pareto import pareto_front
from vsu.analysis.studies.sweep import run_sweep, sample_values, sweep_spec_from_dict
from vsu.design import dump_design_toml, load_design
from vsu.errors import InputError, OutputError
from vsu.report import sweep as sweep_module
from vsu.report import sweep_table
from vsu.report.sweep import SWEEP_FILES, sweep_report
from vsu.report.sweep_table import JOURNAL, SweepTable, read_rows

#: these tests are about the sweep's machinery, not the discretisation: a small mesh and the plane-strain
#: beam pinned, for CI's time (the default accuracy: test_the_default_is_characterises_default_accuracy)
SPEC = {"sample": "lhs", "count": 6, "seed": 2, "elements_per_side": 8, "width_model": "none",
        "parameters": {"thickness_mm": [0.33, 0.42], "half_angle_deg": [24.0, 31.0]}}


@pytest.fixture(scope="module")
def spec():
    return sweep_spec_from_dict(SPEC)


def test_samples_are_seeded_and_within_bounds(spec):
    v = sample_values(spec)
    assert v.shape == (6, 2)
    assert np.all(v[:, 0] >= 0.33) and np.all(v[:, 0] <= 0.42)
    assert np.array_equal(v, sample_values(sweep_spec_from_dict(SPEC)))
    levels = {"thickness_mm": 3, "half_angle_deg": 2}
    grid = sweep_spec_from_dict({**SPEC, "sample": "grid", "levels": levels})
    g = sample_values(grid)
    assert grid.size == 6 and g[:, 0].tolist() == [0.33, 0.33, 0.375, 0.375, 0.42, 0.42]
    sob = sweep_spec_from_dict({**SPEC, "sample": "sobol", "count": 8})
    assert sample_values(sob).shape == (8, 2)


@pytest.mark.parametrize("bad, field", [({"parameters": {"thickness_mm": [0.5]}}, "parameters.thickness_mm"),
                                        ({"parameters": {"thickness_cubits": [1, 2]}}, "parameter"),
                                        ({"sample": "random"}, "sample"), ({"counts": 3}, "counts"),
                                        ({"width_model": "plate"}, "width_model"),
                                        ({"extrapolate": "yes"}, "extrapolate"),
                                        ({"elements_per_side": 7, "extrapolate": True}, "elements_per_side"),
                                        ({"elements_per_side": 6, "extrapolate": True}, "elements_per_side")])
def test_bad_specs_name_the_key(bad, field):
    with pytest.raises(InputError) as info:
        sweep_spec_from_dict({**SPEC, **bad})
    assert info.value.field == field


def test_sweep_equals_one_by_one_characterisations(spec):
    with open_executor(1) as info:
        run = run_sweep(spec, info)
    law = paper_law()
    for p in run.points:
        d = apply_parameters(spec.base, spec.keys, p.values)
        r = characterise(d, spec.loads_N, spec.elements_per_side, width_model="none")
        assert p.status == "ok"
        assert p.metrics == variant_metrics(r, law)
        assert p.stiffness_N_per_m == tuple(r.stiffness_N_per_m)
        assert (p.width_model, p.discretisation) == ("none", r.discretisation)
        assert "one mesh" in p.discretisation and np.isnan(p.stiffness_error_estimate_N_per_m).all()


def test_the_default_is_characterises_default_accuracy(tmp_path):
    """No mesh in the spec: each design as ``characterise`` with no mesh gives it (the part model,
    Richardson-extrapolated from 32/64 with an error estimate per load), and every output names it."""
    spec = sweep_spec_from_dict({"sample": "sobol", "count": 2, "loads_N": [100, 500, 900],
                                 "parameters": {"thickness_mm": [0.33, 0.42]}})
    assert spec.settings()["extrapolate"] and spec.settings()["width_model"] == "plate-strip"
    with open_executor(1) as info:
        rep = sweep_report(spec, tmp_path / "o", info, pdf=False)
    for p in rep.run.points:
        r = characterise(apply_parameters(spec.base, spec.keys, p.values), spec.loads_N)
        assert p.stiffness_N_per_m == tuple(r.stiffness_N_per_m) and r.extrapolation is not None
        assert (p.width_model, p.discretisation) == ("plate-strip", r.discretisation)
        assert p.stiffness_error_estimate_N_per_m == tuple(r.stiffness_error_estimate_N_per_m)
    _, rows = read_rows(tmp_path / "o" / "sweep.csv")
    errors = []
    for r in rows:
        assert r["width_model"] == "plate-strip"
        assert "Richardson-extrapolated from 32/64" in r["discretisation"]
        errors.append(float(r["max_stiffness_error_estimate_percent"]))
        assert 0 < errors[-1] < 0.01  # its own estimate (the model: test_default_vs_3d)
        assert float(r["stiffness_error_estimate_at_900N_N_per_m"]) > 0
    model = json.loads((tmp_path / "o" / "sweep_summary.json").read_text())["model"]
    assert model["width_models"] == {"plate-strip": 2}
    assert model["max_stiffness_error_estimate_percent"] == max(errors)
    assert "Richardson-extrapolated" in rep.model_line and "plate-strip" in rep.model_line


def _csv(tmp_path, name, spec, **kw):
    with open_executor(**kw) as info:
        rep = sweep_report(spec, tmp_path / name, info, pdf=False)
    return (tmp_path / name / "sweep.csv").read_bytes(), rep


def test_processes_and_serial_give_identical_files(tmp_path, spec):
    serial, rep = _csv(tmp_path, "serial", spec, workers=1)
    procs, _ = _csv(tmp_path, "procs", spec, workers=2)
    assert serial == procs
    pareto = [(tmp_path / d / "pareto.csv").read_bytes() for d in ("serial", "procs")]
    assert pareto[0] == pareto[1]
    assert len(serial.decode().splitlines()) == 7 and rep.counts["ok"] == 6 and rep.front


def test_dask_cluster_gives_the_same_files(tmp_path, spec):
    distributed = pytest.importorskip("distributed", reason="the dask extra is not installed "
                                      "(pip install 'vsu[dask]'); .ci/run installs it")
    local, _ = _csv(tmp_path, "local", spec, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        dask, rep = _csv(tmp_path, "dask", spec, dask_scheduler=cluster.scheduler_address)
    assert "Dask" in rep.run.executor
    assert dask == local


def _interrupt_after(monkeypatch, n):
    """SweepTable.append raising KeyboardInterrupt once ``n`` rows are journalled; returns their indices."""
    append = sweep_table.SweepTable.append
    calls = []

    def interrupted(self, spec_, point):
        if len(calls) == n:
            raise KeyboardInterrupt
        calls.append(point.index)
        append(self, spec_, point)

    monkeypatch.setattr(sweep_table.SweepTable, "append", interrupted)
    return calls


def test_interrupted_sweep_resumes_to_the_same_file(tmp_path, spec, monkeypatch):
    full, _ = _csv(tmp_path, "full", spec, workers=1)
    assert sorted(p.name for p in (tmp_path / "full").iterdir()) == ["pareto.csv", "sweep.csv",
                                                                    "sweep_summary.json"]
    with monkeypatch.context() as m:
        calls = _interrupt_after(m, 3)
        with pytest.raises(KeyboardInterrupt), open_executor(1) as info:
            sweep_report(spec, tmp_path / "cut", info, pdf=False)
    # the finished rows are in the journal, and nothing else is written
    assert sorted(p.name for p in (tmp_path / "cut").iterdir()) == [JOURNAL]
    header, rows = read_rows(tmp_path / "cut" / JOURNAL)
    assert [int(r["index"]) for r in rows] == calls == [0, 1, 2]
    # a run killed while writing leaves a partial line: it is dropped and that design done again
    with open(tmp_path / "cut" / JOURNAL, "a") as f:
        f.write("3,deadbeef,ok,,0.4")
    resumed, rep = _csv(tmp_path, "cut", spec, workers=2)
    assert rep.run.skipped == 3 and len(rep.run.points) == 3
    assert resumed == full
    assert not (tmp_path / "cut" / JOURNAL).exists()  # the transaction dropped the journal
    again, rep = _csv(tmp_path, "cut", spec, workers=1)
    assert again == full and rep.run.points == () and rep.run.skipped == 6
    assert not [p for p in tmp_path.iterdir() if "vsu-tmp" in p.name or "vsu-old" in p.name]


def test_the_files_are_one_transaction_over_the_previous_sweep(tmp_path, spec, monkeypatch):
    """A sweep that fails while writing its files (here the PDF) replaces nothing: the folder keeps the
    previous run's files byte for byte (and the user's), no temporary folder is left, and the journal keeps
    the rows done; the rerun finishes from it, keeping the user's file."""
    other = sweep_spec_from_dict({**SPEC, "count": 4})
    out = tmp_path / "o"
    with open_executor(1) as info:
        sweep_report(other, out, info, pdf=True)
    (out / "notes.txt").write_text("mine")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    # and a folder of this spec's sweep, interrupted after two rows
    cut = tmp_path / "c"
    with monkeypatch.context() as m:
        _interrupt_after(m, 2)
        with pytest.raises(KeyboardInterrupt), open_executor(1) as info:
            sweep_report(spec, cut, info, pdf=False)
    (cut / "notes.txt").write_text("mine")

    def broken(*a, **k):
        raise OSError(28, "No space left on device")

    with monkeypatch.context() as m:
        m.setattr(sweep_module, "write_sweep_pdf", broken)
        with pytest.raises(OutputError, match="could not write"), open_executor(1) as info:
            sweep_report(spec, cut, info, pdf=True)
        with pytest.raises(OutputError), open_executor(1) as info:  # and over the finished one: intact
            sweep_report(other, out, info, pdf=True)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in cut.iterdir()) == ["notes.txt", JOURNAL]
    _, rows = read_rows(cut / JOURNAL)
    assert len(rows) == 6  # every design was done before the files failed: the rerun only writes them
    assert not [p for p in tmp_path.iterdir() if "vsu-tmp" in p.name or "vsu-old" in p.name]
    with open_executor(1) as info:
        rep = sweep_report(spec, cut, info, pdf=True)
    assert rep.run.points == () and rep.run.skipped == 6
    assert sorted(p.name for p in cut.iterdir()) == sorted([*SWEEP_FILES, "notes.txt"])
    assert (cut / "notes.txt").read_text() == "mine"
    # --no-pdf over a folder with a PDF: the stale PDF goes (it would disagree with the new files)
    with open_executor(1) as info:
        sweep_report(spec, cut, info, pdf=False)
    assert "sweep.pdf" not in {p.name for p in cut.iterdir()}


def test_a_second_sweep_into_a_running_ones_folder_is_refused(tmp_path, spec):
    keys = sweep_module.point_keys(spec, sample_values(spec))
    with SweepTable(tmp_path / "run", spec, keys) as running:
        running.open_journal()
        with pytest.raises(OutputError, match="another vsu sweep is running"), open_executor(1) as info:
            sweep_report(spec, tmp_path / "run", info, pdf=False)
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == [JOURNAL]


def test_a_directory_of_another_sweep_is_refused(tmp_path, spec):
    _csv(tmp_path, "a", spec, workers=1)
    other = sweep_spec_from_dict({**SPEC, "seed": 3})
    with pytest.raises(InputError, match="another sweep"), open_executor(1) as info:
        sweep_report(other, tmp_path / "a", info, pdf=False)


def test_failing_designs_are_rows_with_status_and_reason(tmp_path):
    base = tmp_path / "base.toml"  # without corner offsets the flat points collide (test_characterise)
    base.write_text(dump_design_toml(load_design("reference").with_changes(corner_offsets="none")))
    spec = sweep_spec_from_dict({"sample": "grid", "levels": {"thickness_mm": 2, "half_angle_deg": 3},
                                 "base": str(base),
                                 "elements_per_side": 16, "loads_N": [100, 5000, 20000],
                                 "parameters": {"thickness_mm": [0.2, 6.0], "half_angle_deg": [3.0, 30.0]}})
    _, rep = _csv(tmp_path, "fail", spec, workers=1)
    _, rows = read_rows(tmp_path / "fail" / "sweep.csv")
    status = {r["status"] for r in rows}
    assert "geometry" in status and "collision" in status, status
    for r in rows:
        assert (r["status"] == "ok") == (r["reason"] == "")
        if r["status"] not in ("ok", "yield"):
            assert r["range"] == ""


def test_guided_chunks_cover_every_item_once_and_shrink_to_one():
    for n, w in ((1024, 2), (6, 2), (100, 1), (1, 4)):
        chunks = list(chunk_bounds(n, w, None))
        assert [a for a, _ in chunks] == [0, *(b for _, b in chunks[:-1])] and chunks[-1][1] == n
        sizes = [b - a for a, b in chunks]
        assert sizes == sorted(sizes, reverse=True) and sizes[-1] == 1
        assert max(sizes) <= executor_module.MAX_CHUNK
    assert [b - a for a, b in chunk_bounds(10, 2, 4)] == [4, 4, 2]


def test_pareto_front():
    y = np.array([[1, 1], [2, 0], [0, 2], [0.5, 0.5], [1, 1], [np.nan, 5]])
    assert pareto_front(y, [True, True]).tolist() == [True, True, True, False, True, False]
    assert pareto_front(y, [False, False]).tolist() == [False, True, True, True, False, False]


def test_cli(tmp_path):
    spec = tmp_path / "spec.toml"
    spec.write_text('sample = "sobol"\ncount = 4\nelements_per_side = 8\nwidth_model = "none"\n[parameters]\n'
                    "thickness_mm = [0.33, 0.42]\n")  # about the CLI: a small mesh, the plane-strain beam
    out = completed("sweep", spec, "--out", tmp_path / "o", "--workers", "1", "--json")  # in-process
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["counts"]["ok"] == 4 and d["evaluated"] == 4
    assert d["model"]["width_models"] == {"none": 4} and "8 elements per side, one mesh" in d["model"][
        "discretisation"][0]
    assert sorted(p.name for p in (tmp_path / "o").iterdir()) == ["pareto.csv", "sweep.csv", "sweep.pdf",
                                                                   "sweep_summary.json"]
    bad = completed("sweep", tmp_path / "missing.toml")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1
    spec.write_text('width_model = "plate"\n[parameters]\nthickness_mm = [0.33, 0.42]\n')
    bad = completed("sweep", spec, "--out", tmp_path / "bad", "--workers", "1")
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "width_model" in bad.stderr
    assert not (tmp_path / "bad").exists()
