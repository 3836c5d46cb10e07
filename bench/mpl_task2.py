#!/usr/bin/python3
"""Task 2 drawn with matplotlib (Agg) at 1600x1000, 100 dpi: the figure a
student would otherwise script by hand; used to compare looks and speed."""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

u, theta, h, g = 10.0, np.radians(42.0), 1.0, 9.81
s, c = np.sin(theta), np.cos(theta)
R = u * u / g * (s * c + c * np.sqrt(s * s + 2 * g * h / (u * u)))
xa, ya = u * u * s * c / g, h + u * u * s * s / (2 * g)
x = np.linspace(0, R, 2000)
y = h + x * np.tan(theta) - g * x * x / (2 * u * u * c * c)

fig, ax = plt.subplots(figsize=(16, 10), dpi=100)
ax.plot(x, y, color="#0072B2", lw=1.9, label="Trajectory")
ax.plot([xa], [ya], "o", color="#D55E00", label=f"Apogee ({xa:.2f}, {ya:.2f}) m")
ax.plot([R], [0], "D", color="#009E73", label=f"Range R = {R:.2f} m")
ax.annotate(f"({xa:.2f}, {ya:.2f}) m", (xa, ya), textcoords="offset points", xytext=(0, 8),
            ha="center")
ax.set_xlabel("Horizontal distance x (m)")
ax.set_ylabel("Height y (m)")
ax.set_title("Task 2: exact trajectory and apogee")
ax.grid(alpha=0.3)
ax.legend()
fig.savefig(sys.argv[1] if len(sys.argv) > 1 else "mpl_task2.png")
