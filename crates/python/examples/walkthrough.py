"""The walk-through of docs/python.md as one script: every number and the figure in that page
come from running it from the repository root (pandas and matplotlib installed):

    python crates/python/examples/walkthrough.py

Each `# %%` cell is a notebook cell of the page.
"""
# %% 1. The paper run
import json
import pathlib
import tempfile
import time

import synctrack

t0 = time.perf_counter()
result = synctrack.run("scenarios/paper.json")
print(f"run: {time.perf_counter() - t0:.3f} s")
print(result)
s = result.summary
print(s["status"], s["tracking"]["max_abs_error"], s["tracking"]["rms_error"])

# %% 2. pandas
df = result.to_pandas()
print(df.shape)
print(df[["t", "y_d", "y_1", "y_6", "u_1"]].iloc[::1000].to_string(index=False))
err = df[[f"y_{i}" for i in range(1, 7)]].sub(df["y_d"], axis=0).abs()
print(err[df["t"] >= 5.0].max().round(5).to_string())

# %% 3. A matplotlib figure
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
ax1.plot(df["t"], df["y_d"], "k--", lw=1.5, label="y_d")
for i in range(1, 7):
    ax1.plot(df["t"], df[f"y_{i}"], lw=0.8, label=f"y_{i}")
    ax2.semilogy(df["t"], (df[f"y_{i}"] - df["y_d"]).abs() + 1e-12, lw=0.8)
ax1.set_ylabel("altitude (m)")
ax1.legend(ncol=4, fontsize=7)
ax2.set_ylabel("|y_i - y_d| (m)")
ax2.set_xlabel("t (s)")
ax2.set_ylim(1e-5, 10)
fig.tight_layout()
fig.savefig("docs/figures/python_altitude.png", dpi=90)

# %% 4. A small sweep
out = pathlib.Path(tempfile.mkdtemp()) / "gain-sweep"
base = json.loads(pathlib.Path("scenarios/paper.json").read_text())
spec = {
    "base": base,
    "axes": [
        {"path": "controller.k", "values": [1.0, 3.0, 10.0]},
        {"path": "sample_period", "values": [0.001, 0.002]},
    ],
}
t0 = time.perf_counter()
counts = synctrack.sweep(spec, out, jobs=2)
print(f"sweep: {time.perf_counter() - t0:.1f} s", counts["ran"], "runs")

# %% 5. A table
import pandas as pd

records = [json.loads(line) for line in open(counts["results"])]
table = pd.DataFrame(
    {
        "k": r["params"]["controller.k"],
        "T (s)": r["params"]["sample_period"],
        "status": r["summary"]["status"],
        "max |e| (m)": r["summary"]["tracking"]["max_abs_error"],
        "rms e (m)": r["summary"]["tracking"]["rms_error"],
        "saturated": r["summary"]["control"]["saturated_fraction_after"],
    }
    for r in records
).sort_values(["T (s)", "k"])
print(table.to_string(index=False, float_format="%.3g"))
