"""`python -m optri.experiments` in its reduced mode produces the figures and
the numbers, and the numbers show what the paper shows."""

import csv
import subprocess
import sys

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_reduced_run_writes_png_and_csv_with_sensible_numbers(tmp_path):
    out = tmp_path / "exp"
    proc = subprocess.run(
        [sys.executable, "-m", "optri.experiments", "--trials", "5", "--out", str(out)],
        capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    for name in ("planar.png", "planar-views.png", "curved.png", "curved-views.png"):
        data = (out / name).read_bytes()
        assert data.startswith(PNG_MAGIC) and len(data) > 5000, name
    assert "trials" in proc.stderr and "100.0%" in proc.stderr  # the progress bar
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert len(rows) == 2 * 6 * 2  # scenes x sigmas x methods
    by = {(r["scene"], float(r["sigma_px"]), r["method"]): r for r in rows}
    for scene in ("planar", "curved"):
        for sigma in (0.5, 1.0, 1.5, 2.0, 2.5, 3.0):
            opt, lin = by[(scene, sigma, "optimal")], by[(scene, sigma, "linear")]
            assert int(opt["trials"]) == 5 and int(opt["points"]) == 121
            e_opt, e_lin = float(opt["mean_err_px2"]), float(lin["mean_err_px2"])
            theory = float(opt["theory_err_px2"])
            assert theory == 3 * sigma**2
            # The optimum minimises each point's error, so also the mean.
            assert e_opt < e_lin
            # chi-square(3) mean over 605 samples: 3 sigma^2 within ~4 standard errors
            assert abs(e_opt / sigma**2 - 3) < 0.5, (scene, sigma, e_opt)
            # 3-D error of the optimum is close to the KCR bound it cannot beat by much
            ratio = float(opt["rms_3d"]) / float(opt["kcr_rms_3d"])
            assert 0.8 < ratio < 1.25, (scene, sigma, ratio)
            assert int(opt["not_ok"]) == 0


def test_bad_options_are_refused_with_a_message(tmp_path):
    for args, word in ((["--trials", "0"], "at least 1"), (["--sigmas", "a,b"], "comma-separated"),
                       (["--scenes", "cube"], "unknown scene")):
        proc = subprocess.run([sys.executable, "-m", "optri.experiments", *args,
                               "--out", str(tmp_path)], capture_output=True, text=True)
        assert proc.returncode == 2 and word in proc.stderr, proc.stderr
