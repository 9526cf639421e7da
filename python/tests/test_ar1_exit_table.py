"""The AR(1) exit table the resting grain uses (src/numerics/ar1_exit_table.inc) is what its script computes."""
import importlib.util
import pathlib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_ar1_exit_table_rows_recomputed():
    spec = importlib.util.spec_from_file_location("ar1_exit_table", ROOT / "scripts" / "ar1_exit_table.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    rows = [line.strip().strip("{},").split(",") for line in (ROOT / "src/numerics/ar1_exit_table.inc").read_text().splitlines()
            if line.startswith("{")]
    assert len(rows) == script.R_COUNT
    for i in (0, 37, 96):
        log_h, quantiles = script.exit_law(script.R_MIN + script.R_STEP * i)
        stored = np.array(rows[i], dtype=float)
        assert abs(stored[0] - log_h) < 1e-9
        assert np.max(np.abs(stored[1:] - quantiles)) < 1e-9
    # more nodes change no entry beyond 1e-8: the Nystrom solution has converged
    log_h, quantiles = script.exit_law(2.0, nodes=240)
    stored = np.array(rows[40], dtype=float)
    assert abs(stored[0] - log_h) < 1e-8 and np.max(np.abs(stored[1:] - quantiles)) < 1e-8
