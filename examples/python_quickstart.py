"""taut from Python: plan the paper's T1 and T2, simulate them, plot the cable tensions and the
tracking error, and run a small robustness study.

    pip install ./python matplotlib
    python examples/python_quickstart.py [OUTPUT_DIR]

Writes tensions.png and tracking_error.png into OUTPUT_DIR (default: the current directory).
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import taut  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

runs = {}
for name in ["paper_t1_line", "paper_t2_circle"]:
    scenario = taut.Scenario.load(ROOT / "scenarios" / f"{name}.toml")
    plan = taut.plan(scenario)
    print(f"{name}: {plan.summary['timing']} plan, tf = {plan.tf_s:.4f} s, binding {plan.summary['binding']}")
    runs[name] = taut.run(scenario)
    r = runs[name]
    print(f"  simulated: max tracking error {1e3 * np.max(r.tracking_error_m):.4f} mm, "
          f"tensions {r.tension_n.min():.2f}..{r.tension_n.max():.2f} N, passed {r.passed}")

fig, axes = plt.subplots(len(runs), 1, figsize=(7, 6), sharex=False)
for ax, (name, r) in zip(axes, runs.items()):
    for i in range(r.tension_n.shape[1]):
        ax.plot(r.time_s, r.tension_mean_n[:, i], label=f"cable {i + 1} (simulated)")
        ax.plot(r.time_s, r.planned_tension_n[:, i], "--", label=f"cable {i + 1} (planned)")
    ax.set(title=name, xlabel="time (s)", ylabel="tension (N)")
    ax.legend(fontsize="small")
fig.tight_layout()
fig.savefig(out / "tensions.png", dpi=100)

fig, ax = plt.subplots(figsize=(7, 3))
for name, r in runs.items():
    ax.plot(r.time_s, 1e3 * r.tracking_error_m, label=name)
ax.set(xlabel="time (s)", ylabel="tracking error (mm)")
ax.legend()
fig.tight_layout()
fig.savefig(out / "tracking_error.png", dpi=100)

# A small robustness study: payload mass and drive friction drawn from [uncertainty].
uncertain = taut.Scenario.load(ROOT / "scenarios" / "t1_uncertain_plant.toml")
study = taut.robust(uncertain, samples=16, seed=1)
lo, hi = study.summary["slack_probability_ci95"]
print(f"robust: slack probability {study.summary['slack_probability']:.3f} (95 % interval {lo:.3f}..{hi:.3f}), "
      f"lowest minimum tension {np.nanmin(study.table['tension_min1_n']):.2f} N (cable 1)")
print(f"wrote {out / 'tensions.png'} and {out / 'tracking_error.png'}")
