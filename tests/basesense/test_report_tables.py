"""basesense report renders an experiment's extra tables (contact-detection's latency table)."""
from __future__ import annotations

from basesense.report import run_section
from experiments import results


def test_extra_tables_are_rendered_as_markdown(tmp_path):
    doc = {"schema": results.SCHEMA, "experiment": "contact-detection", "description": "d", "robot": "puma550",
           "seed": 1, "code_version": "x", "started": "2026-01-01T00:00:00+00:00", "wall_time_s": 1.0,
           "parameters": {}, "controllers": {"puma550": {"metrics": {"false_alarms": {"value": 0, "unit": "count"}},
                                                         "samples": 10, "bag": "", "params_files": []}},
           "thesis": {}, "comparisons": {}, "plots": [],
           "tables": [{"title": "latency", "header": ["speed [deg/s]", "force [N]", "median"],
                       "rows": [[0.0, 10.0, 0.0], [60.0, 2.0, None]]}]}
    run = tmp_path / "contact-detection-20260101-000000"
    run.mkdir()
    results.write(doc, run / "results.json")
    text = run_section(run, tmp_path)
    assert "latency:" in text and "| speed [deg/s] | force [N] | median |" in text
    assert "| 0 | 10 | 0 |" in text and "| 60 | 2 | – |" in text
