#!/usr/bin/env python3
"""Reproduces the time-resolved swimming validation (docs/validation.md (section 4)).

Runs `grft swim --json` over the sweeps of thesis Sec. 3.4 (Fig. 26, 29,
34-35, 37; yaw of Sec. 3.4.3), prints the tables used in the docs, and draws
the figures into docs/figures/ with gnuplot. Usage, from the repository root
after building:  python3 tools/scripts/validate_swim.py [build/tools/grft/grft]
"""
import json
import os
import subprocess
import sys

GRFT = sys.argv[1] if len(sys.argv) > 1 else "build/tools/grft/grft"
FIG = "docs/figures"
LAWS = ["glass-3mm-lp", "glass-3mm-cp", "plastic-6mm"]


def swim(law, **kw):
    args = [GRFT, "swim", "--law", f"fits/{law}.toml", "--json"]
    for k, v in kw.items():
        args += ["--" + k.replace("_", "-"), str(v)]
    out = subprocess.run(args, capture_output=True, text=True).stdout
    r = json.loads(out)
    if r["status"] != "CONVERGED":
        print(f"  [not converged: {law} {kw}: {r['message']}]")
    return r


def predict(law, q, head, xi=1.0, body_length=None, kinematics="inextensible"):
    args = [GRFT, "predict", "--law", f"fits/{law}.toml", "--json", "--amplitude-ratio", str(q),
            "--head", head, "--kinematics", kinematics, "--periods", str(xi)]
    if body_length:
        args += ["--body-length-m", str(body_length)]
    return json.loads(subprocess.run(args, capture_output=True, text=True, check=True).stdout)


def gnuplot(script):
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def block(rows):
    return "\n".join(" ".join(f"{v:.8g}" for v in r) for r in rows) + "\ne\n"


ROBOT_L = 0.48  # the simulated robot: 48 actuated 1 cm elements (Sec. 3.3)
# The robot's N segments (Fig. 23, 26): N - 1 driven actuators, every
# 48/(N - 1)-th of 48, so N - 1 divides 48.
ROBOT_NS = [3, 4, 5, 7, 9, 13, 17, 25, 49]

# (i) and (ii): yaw and speed per cycle versus xi at A/lambda = 0.2.
xis = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.8, 2.0]
print("# (i, ii) xi sweep, A/lambda = 0.2, flat head, Eq. 31 body with 60 segments")
print("law xi speed_per_cycle eta yaw_deg lateral_L wave_axis_yaw_deg")
xi_rows = {}
for law in LAWS:
    rows = []
    for xi in xis:
        r = swim(law, amplitude_ratio=0.2, periods=xi, head="flat", segments=60)
        rows.append((xi, r["speed_per_cycle"], r["wave_efficiency"], r["yaw_amplitude_deg"],
                     r["lateral_amplitude"], r["wave_axis_yaw_amplitude_deg"]))
        print(law, *[f"{v:.4g}" for v in rows[-1]])
    xi_rows[law] = rows
print("# robot (plastic-6mm, N = 7 segments, 6 driven actuators, L = 0.48 m), flat head")
robot_xi = []
for xi in xis:
    r = swim("plastic-6mm", amplitude_ratio=0.2, periods=xi, head="flat", body="robot",
             segments=7, body_length_m=ROBOT_L)
    robot_xi.append((xi, r["speed_per_cycle"], r["wave_efficiency"], r["yaw_amplitude_deg"],
                     r["lateral_amplitude"], r["wave_axis_yaw_amplitude_deg"]))
    print("robot-N7", *[f"{v:.4g}" for v in robot_xi[-1]])

gnuplot(f"""set terminal pngcairo size 1100,450 font 'Sans,10'
set output '{FIG}/swim-xi.png'
set multiplot layout 1,2
set xlabel 'periods along the body xi'
set ylabel 'speed per cycle [L/cycle]'
set key bottom center
plot '-' u 1:2 w lp t 'glass-3mm-lp', '-' u 1:2 w lp t 'glass-3mm-cp', '-' u 1:2 w lp t 'plastic-6mm', '-' u 1:2 w lp t 'robot N=7 (6 mm)'
{block(xi_rows['glass-3mm-lp'])}{block(xi_rows['glass-3mm-cp'])}{block(xi_rows['plastic-6mm'])}{block(robot_xi)}
set ylabel 'yaw amplitude [deg]'
set key top right
plot '-' u 1:6 w lp lc 1 t 'wave axis, glass-3mm-lp', '-' u 1:4 w lp dt 2 lc 1 t 'body (mean angle), glass-3mm-lp', '-' u 1:6 w lp lc 3 t 'wave axis, plastic-6mm', '-' u 1:4 w lp dt 2 lc 3 t 'body, plastic-6mm', '-' u 1:6 w lp lc 4 t 'wave axis, robot N=7'
{block(xi_rows['glass-3mm-lp'])}{block(xi_rows['glass-3mm-lp'])}{block(xi_rows['plastic-6mm'])}{block(xi_rows['plastic-6mm'])}{block(robot_xi)}
unset multiplot
""")

# (iii) torque and power along the body: animal and small amplitude.
print("# (iii) along the body, glass-3mm-lp, xi = 1, flat head, 60 segments")
for q in (0.22, 0.06):
    r = swim("glass-3mm-lp", amplitude_ratio=q, periods=1, head="flat", segments=60,
             plot=f"{FIG}/swim-body-q{q}.png")
    js = r["joints"]
    tq = [j["torque_rms_Nm"] for j in js]
    pw = [j["power_W"] for j in js]
    imax = max(range(len(tq)), key=lambda i: tq[i])
    print(f"A/lambda={q}: tau_rms max {max(tq):.4g} N m at {js[imax]['position']:.3f} L; "
          f"ends {tq[0]:.3g}, {tq[-1]:.3g}; power at ends {pw[0]:.3g} {pw[1]:.3g} .. {pw[-2]:.3g} {pw[-1]:.3g} W, "
          f"max {max(pw):.3g} W; negative joints: {sum(p < 0 for p in pw)}; head share of power "
          f"{r['head_power_W'] / r['dissipated_power_W']:.3f}; yaw {r['yaw_amplitude_deg']:.3g} deg")

# (iv) eta versus the number of robot segments N (Fig. 26).
print("# (iv) robot, plastic-6mm, A/lambda = 0.2, xi = 1, L = 0.48 m: N eta(flat) eta(block) "
      "eta(flat, thrust scale 0.5) eta(block, thrust scale 0.5) beta0_deg")
n_rows = []
for n in ROBOT_NS:
    kw = dict(amplitude_ratio=0.2, periods=1, body="robot", segments=n, body_length_m=ROBOT_L)
    rf = swim("plastic-6mm", head="flat", **kw)
    rb = swim("plastic-6mm", head="block", **kw)
    rf5 = swim("plastic-6mm", head="flat", thrust_scale=0.5, **kw)
    rb5 = swim("plastic-6mm", head="block", thrust_scale=0.5, **kw)
    n_rows.append((n, rf["wave_efficiency"], rb["wave_efficiency"], rf5["wave_efficiency"],
                   rb5["wave_efficiency"], rf["joint_amplitude_deg"]))
    print(*[f"{v:.4g}" for v in n_rows[-1]])
ca = predict("plastic-6mm", 0.2, "flat", body_length=ROBOT_L)["wave_efficiency"]
ca_lat = predict("plastic-6mm", 0.2, "flat", body_length=ROBOT_L, kinematics="lateral")["wave_efficiency"]
cont = swim("plastic-6mm", amplitude_ratio=0.2, periods=1, head="flat", body_length_m=ROBOT_L)
cont_b = swim("plastic-6mm", amplitude_ratio=0.2, periods=1, head="block", body_length_m=ROBOT_L)
print(f"continuous sinusoid (time-resolved) eta = {cont['wave_efficiency']:.4g} (flat), "
      f"{cont_b['wave_efficiency']:.4g} (block); cycle-averaged eta = {ca_lat:.4g} (lateral, "
      f"Fig. 26's grey line), {ca:.4g} (inextensible)")
gnuplot(f"""set terminal pngcairo size 700,450 font 'Sans,10'
set output '{FIG}/swim-robot-n.png'
set xlabel 'robot segments N (N - 1 driven actuators)'
set ylabel 'wave efficiency eta'
set logscale x
set key bottom right
set yrange [0:*]
plot '-' u 1:2 w lp pt 7 t 'robot (Eq. 32), flat head', '-' u 1:3 w lp pt 5 t 'robot, block head (Fig. 48)', {cont['wave_efficiency']} w l dt 2 t 'continuous sinusoid, time-resolved', {ca_lat} w l dt 3 t 'cycle-averaged, lateral (Fig. 26 grey line)', '-' u 1:2 w p pt 9 ps 2 t 'thesis DEM (Fig. 26)'
{block(n_rows)}{block(n_rows)}7 0.36
15 0.54
48 0.54
e
""")

# (v) cost of transport versus A/lambda (Fig. 37).
print("# (v) A/lambda sweep, xi = 1, flat head, 60 segments, f = 1 Hz")
qs = [0.04, 0.06, 0.08, 0.1, 0.12, 0.15, 0.18, 0.2, 0.22, 0.25, 0.28, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6]
cot_rows = {}
for law in LAWS:
    rows = []
    for q in qs:
        r = swim(law, amplitude_ratio=q, periods=1, head="flat", segments=60)
        rows.append((q, r["speed_per_cycle"], r["actuator_power_W"], r["cost_of_transport"],
                     r["wave_efficiency"]))
    cot_rows[law] = rows
    best = min(rows, key=lambda t: t[3])
    fast = max(rows, key=lambda t: t[1])
    print(f"{law}: CoT min {best[3]:.4g} J/m at A/lambda = {best[0]}; speed max {fast[1]:.4g} L/cycle at A/lambda = {fast[0]}")
    for t in rows:
        print("  ", *[f"{v:.4g}" for v in t])
gnuplot(f"""set terminal pngcairo size 1300,420 font 'Sans,10'
set output '{FIG}/swim-cot.png'
set multiplot layout 1,3
set xlabel 'A/lambda'
set key top right
set ylabel 'speed per cycle [L/cycle]'
plot '-' u 1:2 w lp t 'glass-3mm-lp', '-' u 1:2 w lp t 'glass-3mm-cp', '-' u 1:2 w lp t 'plastic-6mm'
{block(cot_rows['glass-3mm-lp'])}{block(cot_rows['glass-3mm-cp'])}{block(cot_rows['plastic-6mm'])}
set ylabel 'actuator power at 1 Hz [W]'
plot '-' u 1:3 w lp t 'glass-3mm-lp', '-' u 1:3 w lp t 'glass-3mm-cp', '-' u 1:3 w lp t 'plastic-6mm'
{block(cot_rows['glass-3mm-lp'])}{block(cot_rows['glass-3mm-cp'])}{block(cot_rows['plastic-6mm'])}
set ylabel 'cost of transport [J/m]'
set logscale y
plot '-' u 1:4 w lp t 'glass-3mm-lp', '-' u 1:4 w lp t 'glass-3mm-cp', '-' u 1:4 w lp t 'plastic-6mm'
{block(cot_rows['glass-3mm-lp'])}{block(cot_rows['glass-3mm-cp'])}{block(cot_rows['plastic-6mm'])}
unset multiplot
""")

# Recoil: time-resolved versus cycle-averaged at xi = 1.
print("# recoil, xi = 1, A/lambda = 0.2, continuous sinusoid with 240 elements")
for law in LAWS:
    for head in ("none", "flat"):
        ca = predict(law, 0.2, head)["wave_efficiency"]
        no = swim(law, amplitude_ratio=0.2, periods=1, head=head, elements=240, recoil="none")
        fr = swim(law, amplitude_ratio=0.2, periods=1, head=head, elements=240)
        print(f"{law} head={head}: cycle-averaged {ca:.4f}, no recoil {no['wave_efficiency']:.4f}, "
              f"free recoil {fr['wave_efficiency']:.4f} ({100 * (fr['wave_efficiency'] / ca - 1):+.1f}%), "
              f"yaw {fr['yaw_amplitude_deg']:.2f} deg, lateral {fr['lateral_amplitude']:.4f} L")
