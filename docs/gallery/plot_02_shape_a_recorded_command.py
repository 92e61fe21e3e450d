"""
Shape a recorded velocity command
=================================

A shaper does not need a model of the whole crane, only the swing frequency
and damping: it filters whatever velocity command the operator gives. This
tutorial takes a logged operator command (a CSV file of trolley velocity
against time), shapes it with the ZVD shaper of the crane measured in the
first tutorial (6.2 s swing period, 2 % damping), writes the shaped command
back to CSV, and plays both commands on the simulated planar crane to compare
the swing they leave behind. The number to look at is the *residual swing*,
the largest swing amplitude over the 5 s after the trolley has stopped at its
target.

The files are written into a temporary folder that is deleted at the end.
"""

# %%
# A recorded operator command
# ---------------------------
#
# Real logs come from the drive controller or a PLC; here we make one up so
# that the tutorial is self-contained. The operator pushes the joystick to
# 0.4 m/s with a 0.8 s ramp, travels, brakes, waits, then inches the trolley
# 0.3 m further, as operators do when a load has to be placed precisely. A
# little seeded joystick noise and the drive's 1 mm/s resolution make it look
# like a log. It is sampled at 50 Hz, the simulated crane's control rate.

import csv
import math
import tempfile
from pathlib import Path

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

import crane_envs  # noqa: F401  (registers the env ids)
from baselines import plots, shapers
from baselines.reference_commands import SampledCommand, shape_command, trapezoidal_move

dt = 0.02  # s, 50 Hz
rng = np.random.default_rng(0)
main_move = trapezoidal_move(3.6, 0.4, 0.5).velocity_command(dt)  # 3.6 m at 0.4 m/s, 0.5 m/s^2
inching = trapezoidal_move(0.3, 0.15, 0.5).velocity_command(dt)  # 0.3 m at 0.15 m/s
pause = np.zeros(round(1.5 / dt))
velocity = np.concatenate([pause[:10], main_move.values, pause, inching.values, pause])
moving = velocity != 0.0
velocity[moving] += rng.normal(0.0, 0.002, moving.sum())  # joystick noise, m/s
velocity = np.round(velocity, 3)  # 1 mm/s resolution
time = np.arange(velocity.size) * dt

workdir = tempfile.TemporaryDirectory()
log_path = Path(workdir.name) / "operator_log.csv"
with log_path.open("w", newline="") as f:
    writer = csv.writer(f)
    writer.writerow(["time_s", "trolley_velocity_m_per_s"])
    writer.writerows((f"{t:.2f}", f"{v:.3f}") for t, v in zip(time, velocity, strict=True))
print(f"wrote {velocity.size} samples ({time[-1] + dt:.2f} s) to {log_path.name}")

# %%
# CSV in
# ------
#
# Reading the log back is all a user of the library starts from. The sample
# period must be uniform: check it rather than assume it.

with log_path.open(newline="") as f:
    rows = list(csv.DictReader(f))
t_log = np.array([float(r["time_s"]) for r in rows])
v_log = np.array([float(r["trolley_velocity_m_per_s"]) for r in rows])
steps = np.diff(t_log)
if not np.allclose(steps, steps[0], rtol=0.0, atol=1e-6):
    raise ValueError("the log is not uniformly sampled: resample it first")
recorded = SampledCommand(v_log, float(steps[0]))
print(
    f"recorded: {recorded.n_samples} samples at dt = {recorded.dt} s, "
    f"{recorded.duration:.2f} s, travel {recorded.integral():.4f} m"
)

# %%
# Shape it
# --------
#
# The shaper is designed from the measurements of the first tutorial (the
# damped period and the log decrement of two peaks), exactly as you would
# for your own crane. :func:`~baselines.reference_commands.shape_command`
# convolves the sampled command with the shaper's impulses; an impulse that
# falls between two samples is split between them, so nothing is lost to
# rounding. ``extend="zero"`` says the log ends at rest. The shaped command
# is longer by the shaper's duration and travels exactly the same distance,
# because the impulses sum to one.

period, peak_1, peak_2 = 6.2, 10.0, 8.82  # s, deg, deg: the measurements
delta = math.log(peak_1 / peak_2)
zeta = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
omega = 2.0 * math.pi / period / math.sqrt(1.0 - zeta**2)  # rad/s, undamped
zvd = shapers.zvd(omega, zeta)
shaped = shape_command(recorded, zvd, extend="zero")
print(f"ZVD for omega = {omega:.4f} rad/s, zeta = {zeta:.4f}: {zvd}")
print(
    f"shaped:   {shaped.n_samples} samples, {shaped.duration:.2f} s "
    f"(+{shaped.duration - recorded.duration:.2f} s), travel {shaped.integral():.4f} m, "
    f"peak {shaped.values.max():.3f} m/s (recorded {recorded.values.max():.3f} m/s)"
)

# %%
# CSV out
# -------
#
# The shaped command goes back to the drive (or the PLC) in the same format.

shaped_path = Path(workdir.name) / "operator_log_zvd.csv"
with shaped_path.open("w", newline="") as f:
    writer = csv.writer(f)
    writer.writerow(["time_s", "trolley_velocity_m_per_s"])
    writer.writerows(
        (f"{t:.2f}", f"{v:.6f}") for t, v in zip(shaped.times, shaped.values, strict=True)
    )
lines = shaped_path.read_text().splitlines()
print(f"{shaped_path.name}: the header and the samples from 1.00 s on:")
for line in [*lines[:1], *lines[51:56], "..."]:
    print("   ", line)

# %%
# Play both commands on the simulated crane
# -----------------------------------------
#
# ``crane_envs/PlanarCrane-v0`` is a trolley on a rail with a payload on a
# cable. We set it up as the measured crane: the cable length of a pendulum
# with the measured frequency, :math:`l = g/\omega^2`, and the measured
# damping; a long rail and a 40 s episode for the long moves. Its action is
# the velocity command as a fraction of the drive's top speed (0.5 m/s), and
# its drive accelerates at up to 1 m/s², more than either command asks for,
# so it follows them. The move's target is the distance the log travels
# (``reset(options={"distance": ...})``), so the env can tell when the move
# has ended and measure the residual swing from there on.

env = gym.make(
    "crane_envs/PlanarCrane-v0",
    cable_length=9.81 / omega**2,
    damping_ratio=zeta,
    rail_limits=(-5.0, 5.0),
    episode_duration=40.0,
)
model = env.unwrapped.modal_model()
print(
    f"env: cable {env.unwrapped.config.cable_length:.3f} m, modal frequency "
    f"{model.frequencies[0]:.4f} rad/s, damping {model.damping_ratios[0]:.4f}"
)
top_speed = env.unwrapped.max_speeds["trolley"]


def play(command: SampledCommand) -> tuple[dict[str, float], np.ndarray, np.ndarray]:
    """Run one episode on ``command`` (zero after it); return the metrics, times and swing."""
    env.reset(seed=0, options={"distance": command.integral()})
    times, swing = [0.0], [0.0]
    k = 0
    while True:
        v = command.values[k] if k < command.n_samples else 0.0
        action = np.array([v / top_speed], dtype=np.float32)
        _, _, terminated, truncated, info = env.step(action)
        k += 1
        times.append(k * dt)
        swing.append(info["swing_amplitude"])
        if terminated or truncated:
            return info["episode_metrics"], np.array(times), np.array(swing)


results = {"recorded": play(recorded), "ZVD-shaped": play(shaped)}
print(f"{'command':12s} {'residual swing':>15s} {'peak swing':>11s} {'move time':>10s}")
for name, (m, _, _) in results.items():
    print(
        f"{name:12s} {math.degrees(m['residual_swing']):13.3f} ° "
        f"{math.degrees(m['peak_swing']):9.3f} ° {m['move_time']:8.2f} s"
    )
residual = {name: m["residual_swing"] for name, (m, _, _) in results.items()}
ratio = residual["ZVD-shaped"] / residual["recorded"]
print(f"the shaped command leaves {100 * ratio:.2f} % of the recorded command's residual swing")
length = env.unwrapped.config.cable_length
for name, r in residual.items():
    print(f"{name}: the payload sways by {1000 * length * math.sin(r):.1f} mm after the move")

# %%
# The recorded command leaves the payload swinging by almost 4° after the
# move, which on a 9.5 m rope is a sway of more than half a metre. The shaped
# command leaves a twentieth of a per cent of that (a couple of thousandths
# of a degree), and the swing during the move peaks lower too (the top plot
# below shows why: each speed change is spread over one swing period). The
# price is the shaper's duration: the move ends one period, 6.2 s, later.
# The colours are those every figure of the documentation gives the unshaped
# command and ZVD (:func:`baselines.plots.policy_style`).

styles = {}
for label, policy_name in (("recorded", "unshaped"), ("ZVD-shaped", "zvd")):
    style = plots.policy_style(policy_name)
    styles[label] = {"color": style.colour, "linestyle": style.linestyle}
fig, (ax_v, ax_s) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
plots.plot_time_responses(
    {"recorded": (recorded.times, recorded.values), "ZVD-shaped": (shaped.times, shaped.values)},
    ylabel="trolley velocity command (m/s)",
    steps=True,
    styles=styles,
    ax=ax_v,
)
ax_v.set_xlabel("")
plots.plot_time_responses(
    {name: (t, swing) for name, (_, t, swing) in results.items()},
    ylabel="swing amplitude (deg)",
    scale=180.0 / math.pi,
    styles=styles,
    ax=ax_s,
)
for m, _, _ in results.values():
    ax_s.axvline(m["move_time"], color="0.6", linestyle=":", linewidth=1.0)
ax_s.set_title("swing amplitude (dotted: end of each move)")
fig.tight_layout()

workdir.cleanup()

# %%
# To use your own log, replace the first cell with your file, check the
# sample period, and design the shaper from your crane's measurements (the
# first tutorial). If the log's rate differs from your drive's command rate,
# resample it first (``numpy.interp``), since a sampled command holds each
# value for one sample period.
