"""esv in ten lines of Python: the guarantee, one simulation against its envelope, a 200-case
Monte Carlo campaign summarised with pandas.

    PYTHONPATH=build/release/python python3 examples/quickstart.py [FIGURE.png]
"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import esv

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
campaign = os.path.join(root, "campaigns", "paper", "ex3_2_theorem1.toml")
figure = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"

g = esv.bounds(campaign)
print(f"epsilon* = {g['epsilon_star']:.4g}, delta = {g['delta']}, refined UB = {g.get('refined_B')}")

s = esv.simulate(campaign, horizon=1500.0)
print(f"simulation: {s['figures']['status']}, max |vartheta_err| / B = "
      f"{s['figures']['max_envelope_ratio']:.3f}")
fig, axes = plt.subplots(len(s["vartheta_err"]), 1, sharex=True, figsize=(7, 5))
for i, ax in enumerate(axes):
    ax.plot(s["t"], abs(s["vartheta_err"][i]), lw=0.8, label=f"|vartheta_err_{i + 1}(t)|")
    ax.plot(s["t"], s["envelope"][i], "k--", lw=1.0, label=f"B_{i + 1}(t)")
    ax.set_yscale("log")
    ax.legend(loc="upper right")
axes[-1].set_xlabel("t (s)")
fig.tight_layout()
fig.savefig(figure, dpi=120)
print(f"figure: {figure}")

r = esv.run(campaign, cases=(0, 200))
print(r.rows.groupby("status").size().to_string())
print(r.rows.groupby("delay_kind")["worst_ratio"].describe()[["count", "mean", "max"]].to_string())
