#!/usr/bin/python3
"""Reruns the fast commands behind the numbers in docs/validation.md and checks
the quoted numbers against the printed ones, to the digits quoted (issue 18).

Usage: tools/scripts/validation-numbers.py [GRFT_EXE] [SOURCE_DIR] [-v]
  GRFT_EXE    default build/release/tools/grft/grft
  SOURCE_DIR  default the repository holding this script

Prints one line per mismatch (file:line, quoted, printed) and exits 1 when a
quoted number is stale; -v prints every comparison. Run by ctest as
cli.validation_numbers. Covered: the sweep table of Sec. 1, the head-drag
numbers under it and its head-readings table, the region errors, coefficients and split sensitivity of
Sec. 2, the fits of the synthetic tables in Sec. 3, the lift
tables of Sec. 5 (wedge-model shapes, depth, wedge sweep, Li 2013). Numbers
from DEM runs, fits and optimizations are not rerun here (minutes to hours).
"""
import json
import os
import re
import subprocess
import sys

NUM = re.compile(r"[−+-]?\d+(?:\.\d+)?(?:e[−+-]?\d+)?")


class Doc:
    def __init__(self, path):
        self.rel = os.path.relpath(path)
        self.lines = open(path, encoding="utf-8").read().split("\n")
        self.text = "\n".join(self.lines)

    def anchor(self, text):
        for i, l in enumerate(self.lines):
            if text in l:
                return i
        raise KeyError(f"{self.rel}: no line containing {text!r}")

    def row(self, after, *label):
        """Cells after the label cells of the first table row below `after`."""
        for i in range(self.anchor(after), len(self.lines)):
            l = self.lines[i].strip()
            if l.startswith("|"):
                cs = [c.strip() for c in l.strip("|").split("|")]
                if tuple(cs[:len(label)]) == label:
                    return cs[len(label):], i + 1
        raise KeyError(f"{self.rel}: no row {label} below {after!r}")

    def phrase(self, pattern):
        """The numbers of pattern's groups (whitespace in pattern matches any)."""
        m = re.search(pattern.replace(" ", r"\s+"), self.text)
        if not m:
            raise KeyError(f"{self.rel}: no text matching {pattern!r}")
        line = self.text.count("\n", 0, m.start()) + 1
        return list(m.groups()), line


def same(quoted, value):
    q = quoted.replace("−", "-").lstrip("+")
    d = len(q.split(".")[1]) if "." in q else 0
    return float(f"{value:.{d}f}") == float(q), f"{value:.{d}f}"


class Checker:
    def __init__(self, exe, src, verbose):
        self.exe, self.src, self.verbose = exe, src, verbose
        self.compared, self.failures = 0, []

    def json(self, *args):
        p = subprocess.run([self.exe, *args, "--json"], cwd=self.src, capture_output=True,
                           text=True, timeout=60)
        if p.returncode != 0:
            raise RuntimeError(f"grft {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
        return json.loads(p.stdout)

    def csv(self, *args):
        p = subprocess.run([self.exe, *args], cwd=self.src, capture_output=True, text=True,
                           timeout=60, check=True)
        rows = [l.split(",") for l in p.stdout.splitlines() if l and not l.startswith("#")]
        return [dict(zip(rows[0], map(float, r))) for r in rows[1:]]

    def compare(self, doc, line, what, quoted, value):
        self.compared += 1
        ok, printed = same(quoted, value)
        msg = f"{doc.rel}:{line}: {what}: quoted {quoted}, printed {printed} ({value:.6g})"
        if self.verbose:
            print(("ok   " if ok else "FAIL ") + msg)
        if not ok:
            self.failures.append(msg)


def check_all(c, doc):
    # Sec. 1: the sweep table and the head drag under it.
    sec = "## 1. Cycle-averaged RFT"
    for law in ["glass-0.3mm-lp", "glass-0.3mm-cp", "glass-3mm-lp", "glass-3mm-cp",
                "plastic-6mm", "viscous-ratio-2"]:
        for head, flag in (("NH", "none"), ("FH", "flat")):
            try:
                cells, line = doc.row(sec, law, head)
            except KeyError:
                continue
            pts = c.json("sweep", "--law", f"fits/{law}.toml", "--head", flag,
                         "--amplitude-ratio", "0.005:1:0.005")["points"]
            at = {round(p["amplitude_ratio"], 4): p for p in pts}
            best = max(pts, key=lambda p: p["speed_per_cycle"])
            values = [at[0.2]["wave_efficiency"], at[0.25]["wave_efficiency"],
                      at[0.3]["wave_efficiency"], best["speed_per_cycle"],
                      best["amplitude_ratio"]]
            for name, cell, v in zip(["eta(0.2)", "eta(0.25)", "eta(0.3)", "max speed",
                                      "at A/lambda"], cells, values):
                c.compare(doc, line, f"{law} {head} {name}", cell, v)

    p = c.json("predict", "--law", "fits/glass-0.3mm-lp.toml", "--amplitude-ratio", "0.25",
               "--head", "flat")
    (hd, th), line = doc.phrase(r"mean head drag at A/λ = 0.25 is ([\d.]+) N against ([\d.]+) N")
    c.compare(doc, line, "0.3mm-lp FH head drag", hd, -p["head_force_N"])
    c.compare(doc, line, "0.3mm-lp FH thrust", th, p["thrust_N"])
    p = c.json("predict", "--law", "fits/glass-0.3mm-lp.toml", "--amplitude-ratio", "0.25",
               "--head", "flat", "--head-scale", "6")
    (eta, hd), line = doc.phrase(r"`--head-scale 6` gives ([\d.]+), a mean head force of ([\d.]+) N")
    c.compare(doc, line, "head-scale 6 eta", eta, p["wave_efficiency"])
    c.compare(doc, line, "head-scale 6 head force", hd, -p["head_force_N"])
    # Sec. 1: the head readings for the 0.3 mm sets, side by side (grft sweep --heads).
    sec = "### Head readings for the sandfish in 0.3 mm glass"
    readings = [("NH", "none"), ("FH, the cap (default)", "flat"),
                ("FH, the 4 cm cylinder, following θ", "cylinder"),
                ("FH, the 4 cm cylinder, face-on", "cylinder-constant")]
    for law in ["glass-0.3mm-lp", "glass-0.3mm-cp"]:
        by = c.json("sweep", "--law", f"fits/{law}.toml", "--heads",
                    ",".join(h for _, h in readings), "--amplitude-ratio", "0.22:0.25:0.03")["by_head"]
        for label, head in readings:
            cells, line = doc.row(sec, law, label)
            pts = {round(p["amplitude_ratio"], 4): p for p in by[head]}
            values = [pts[0.22]["wave_efficiency"], pts[0.25]["wave_efficiency"],
                      pts[0.22]["head_force_N"]]
            for name, cell, v in zip(["eta(0.22)", "eta(0.25)", "head force"], cells[1:], values):
                c.compare(doc, line, f"{law} {head} {name}", cell, v)
    # ... and the same heads in the time-resolved model with recoil.
    nums, line = doc.phrase(r"none / flat / cylinder, ([\d.]+) / ([\d.]+) / ([\d.]+) \(LP\) and "
                            r"([\d.]+) / ([\d.]+) / ([\d.]+)")
    k = 0
    for law in ["glass-0.3mm-lp", "glass-0.3mm-cp"]:
        for head in ["none", "flat", "cylinder"]:
            j = c.json("swim", "--law", f"fits/{law}.toml", "--amplitude-ratio", "0.22", "--head", head)
            c.compare(doc, line, f"{law} swim {head} eta", nums[k], j["wave_efficiency"])
            k += 1
    base = ["predict", "--law", "fits/glass-3mm-lp.toml", "--amplitude-ratio", "0.25",
            "--head", "flat", "--thrust-scale", "0.5"]
    (e1,), line = doc.phrase(r"Fig. 15's red curve\) grft gives ([\d.]+)")
    c.compare(doc, line, "thrust-scale 0.5 eta", e1, c.json(*base)["wave_efficiency"])
    (e2,), line = doc.phrase(r"scaling the normal force alone gives ([\d.]+)")
    c.compare(doc, line, "thrust-scale-mode normal eta", e2,
              c.json(*base, "--thrust-scale-mode", "normal")["wave_efficiency"])

    # Sec. 2: errors per region and the region coefficients.
    for law in ["glass-3mm-lp", "glass-3mm-cp", "glass-0.3mm-lp", "glass-0.3mm-cp",
                "plastic-6mm"]:
        r = c.json("regions", "--law", f"fits/{law}.toml")
        pts = r["points"]
        at01 = next(p for p in pts if abs(p["amplitude_ratio"] - 0.01) < 1e-9)
        pr, be = r["max_abs_error"]["printed"], r["max_abs_error"]["best"]
        values = [[r["bounds"]["psi_12_deg"], r["bounds"]["psi_23_deg"]], [pr[0]], [pr[1]],
                  [pr[2]], [be[0]], [be[2]],
                  [max(p["eta_printed"] for p in pts if p["region"] == 2)],
                  [at01["eta_printed"] / at01["eta_numerical"]]]
        cells, line = doc.row("### Error per region", law)
        for k, (cell, vs) in enumerate(zip(cells, values)):
            for q, v in zip(NUM.findall(cell), vs):
                c.compare(doc, line, f"{law} region errors column {k + 2}", q, v)
        co = r["coefficients"]
        keys = ["C1_S_perp_Pa", "C1_par_Pa_per_rad", "C2_S_perp_Pa", "C2_perp_Pa_per_rad",
                "C2_S_par_Pa", "C3_perp_Pa_per_rad", "C3_S_par_Pa", "C3_par_Pa_per_rad"]
        cells, line = doc.row("Region coefficients (Pa, Pa/rad)", law)
        for key, cell in zip(keys, cells):
            c.compare(doc, line, f"{law} {key}", cell, co[key])
        res = r.get("residuals")
        if res and len(cells) > 8:
            qs = NUM.findall(cells[8])
            vs = [x for rr in res for x in (rr["rms_perp_Pa"], rr["rms_par_Pa"])]
            for q, v in zip(qs, vs):
                c.compare(doc, line, f"{law} RMS residual", q, v)

    # Sec. 2: sensitivity to the region split.
    sec = "### Sensitivity to the region split"
    for law in ["glass-3mm-lp", "glass-3mm-cp", "glass-0.3mm-lp", "glass-0.3mm-cp",
                "plastic-6mm"]:
        split = {k: c.json("regions", "--law", f"fits/{law}.toml", "--split", k)
                 for k in ("mean-psi", "fixed-psi", "fixed-both")}

        def max22(r):
            return max(p["eta_printed"] for p in r["points"] if p["region"] == 2)
        fp, fb = split["fixed-psi"], split["fixed-both"]
        values = [[max22(split["mean-psi"])],
                  [fp["bounds"]["amplitude_12"], fp["bounds"]["amplitude_23"]],
                  [fp["max_abs_error"]["printed"][2]], [max22(fb)],
                  [fb["max_abs_error"]["printed"][1]]]
        cells, line = doc.row(sec, law)
        for k, (cell, vs) in enumerate(zip(cells, values)):
            for q, v in zip(NUM.findall(cell), vs):
                c.compare(doc, line, f"{law} split column {k + 2}", q, v)

    # Sec. 3: fits of the synthetic tables (value ± stderr per parameter, chi2/dof).
    sec = "## 3. Fitting force laws"
    fits = [("3 mm LP sidewall, 5 %, seed 1", "eq13", "sidewall", "glass-3mm-lp-sidewall-noise5pct-seed1"),
            ("3 mm CP sidewall, 5 %, seed 3", "eq13", "sidewall", "glass-3mm-cp-sidewall-noise5pct-seed3"),
            ("6 mm sidewall, 5 %, seed 4", "eq13", "sidewall", "plastic-6mm-sidewall-noise5pct-seed4"),
            ("6 mm end cap, 5 %, seed 5", "eq13", "endcap", "plastic-6mm-endcap-noise5pct-seed5"),
            ("0.3 mm LP totals (Eq. 11), 3 %, seed 6", "eq11", None, "glass-0.3mm-lp-eq11-total-noise3pct-seed6"),
            ("0.3 mm CP totals (Eq. 11), 3 %, seed 7", "eq11", None, "glass-0.3mm-cp-eq11-total-noise3pct-seed7"),
            ("viscous (Eq. 10), 2 %, seed 8", "eq10", None, "viscous-ratio-2-noise2pct-seed8")]
    for label, model, part, data in fits:
        cells, line = doc.row(sec, label)
        args = ["fit", "--model", model, "--data", f"data/synthetic/{data}.csv"]
        j = c.json(*args, *(["--part", part] if part else []))
        values = [x for p in j["parameters"] for x in (p["value"], p["stderr"])]
        if "ρ(C_S, γ)" in cells[0]:
            values.append(j["correlation"][0][3])
        quoted = NUM.findall(cells[0])
        if len(quoted) != len(values):
            raise KeyError(f"{doc.rel}:{line}: {len(quoted)} numbers for {len(values)} values")
        for q, v in zip(quoted, values):
            c.compare(doc, line, f"fit {data}", q, v)
        c.compare(doc, line, f"fit {data} chi2/dof", cells[-1], j["reduced_chi2"])

    # Sec. 5: lift from the wedge-model table, by shape and by depth.
    sec = "### Lift on cylinder, square and half-cylinder"
    table = ["--stress", "data/plate/wedge-model-default.csv", "--size-m", "0.0254",
             "--length-m", "0.1"]
    shapes = [("cylinder", "cylinder"), ("square", "square"),
              ("half-cylinder, flat side down", "half-cylinder-flat-down"),
              ("half-cylinder, flat side up", "half-cylinder-flat-up")]
    for label, shape in shapes:
        cells, line = doc.row(sec, label)
        j = c.json("lift", *table, "--shape", shape, "--depth-m", "0.04")
        flat = c.json("lift", *table, "--shape", shape, "--depth-m", "0.04",
                      "--no-depth-correction")
        c.compare(doc, line, f"{shape} drag_N", NUM.findall(cells[0])[0], j["drag_N"])
        c.compare(doc, line, f"{shape} lift_N", NUM.findall(cells[1])[0], j["lift_N"])
        c.compare(doc, line, f"{shape} lift without depth correction",
                  NUM.findall(cells[3])[0], flat["lift_N"])
    for label, shape in (("cylinder lift_N", "cylinder"), ("square lift_N", "square"),
                         ("half-cylinder (flat down) lift_N", "half-cylinder-flat-down")):
        cells, line = doc.row(sec, label)
        for depth, cell in zip(("0.02", "0.04", "0.06", "0.08"), cells):
            j = c.json("lift", *table, "--shape", shape, "--depth-m", depth)
            c.compare(doc, line, f"{shape} lift at {depth} m", cell, j["lift_N"])

    # Sec. 5: lift and drag against wedge angle.
    sec = "### Lift against wedge angle"
    rows = c.csv("lift", "--model", "wedge", "--sweep-wedge", "25:155:1", "--size-m", "0.05",
                 "--depth-m", "0.065", "--length-m", "0.055")
    by = {round(r["alpha_deg"]): r for r in rows}
    angles, _ = doc.row(sec, "α")
    for what in ("lift_N", "drag_N"):
        cells, line = doc.row(sec, what)
        for a, cell in zip(angles, cells):
            if cell:
                c.compare(doc, line, f"wedge {a} {what}", cell, by[int(a.rstrip("°"))][what])

    # Sec. 5: the Li, Zhang & Goldman (2013) law.
    sec = "### The Li, Zhang & Goldman (2013) law"
    for label, shape in shapes[:3]:
        cells, line = doc.row(sec, label)
        j = c.json("lift", "--model", "li2013", "--li-zeta-N-m3", "2.569e5", "--shape", shape,
                   "--size-m", "0.0254", "--depth-m", "0.04", "--length-m", "0.1")
        c.compare(doc, line, f"li2013 {shape} drag_N", NUM.findall(cells[0])[0], j["drag_N"])
        c.compare(doc, line, f"li2013 {shape} lift_N", NUM.findall(cells[1])[0], j["lift_N"])


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("-")]
    src = os.path.abspath(args[1] if len(args) > 1 else
                          os.path.join(os.path.dirname(__file__), "..", ".."))
    exe = os.path.abspath(args[0] if args else
                          os.path.join(src, "build/release/tools/grft/grft"))
    c = Checker(exe, src, "-v" in sys.argv)
    doc = Doc(os.path.join(src, "docs", "validation.md"))
    check_all(c, doc)
    print(f"docs/validation.md: {c.compared} quoted numbers compared with the commands' "
          f"output, {len(c.failures)} stale")
    if not c.verbose:
        for f in c.failures:
            print("FAIL " + f)
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
