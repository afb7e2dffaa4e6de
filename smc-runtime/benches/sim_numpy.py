"""The closed loop of `benches/sim.rs` written with numpy, for the throughput ratio (issue 4).

Thesis §6.4 case 1, new fractional interpolation: x'' = u, x1d = 1 - sin t, sigma = e2 + 5 e1,
u = sin t - 5 e2 - k (|s| + d1) s / (|s| + d)^2, Ts = 0.02 s, 20 s (1000 samples), RK4 with
10 sub-steps per sample, controller sampled and held (ZOH). Prints samples per second.

    python3 smc-runtime/benches/sim_numpy.py
"""
import time

import numpy as np

K, D = 10.1, 0.2
D1 = D * (2.0 + D / 0.1)
TS, T_END, SUB = 0.02, 20.0, 10


def f(_t, x, u):
    return np.array([x[1], u])


def control(t, x):
    e1 = x[0] - (1.0 - np.sin(t))
    e2 = x[1] + np.cos(t)
    s = e2 + 5.0 * e1
    return np.sin(t) - 5.0 * e2 - K * (abs(s) + D1) * s / (abs(s) + D) ** 2


def run():
    x = np.array([1.5, 0.0])
    h = TS / SUB
    n = int(round(T_END / TS))
    for k in range(n):
        t = k * TS
        u = control(t, x)
        for j in range(SUB):
            tj = t + j * h
            k1 = f(tj, x, u)
            k2 = f(tj + h / 2, x + h / 2 * k1, u)
            k3 = f(tj + h / 2, x + h / 2 * k2, u)
            k4 = f(tj + h, x + h * k3, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x, n


if __name__ == "__main__":
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        x, n = run()
        best = min(best, time.perf_counter() - t0)
    print(f"numpy closed loop: {n} samples in {best*1e3:.1f} ms = {n/best:.0f} samples/s (x = {x})")
