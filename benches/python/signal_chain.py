#!/usr/bin/env python3
"""The signal chain of benches/signal_chain.rs in numpy/scipy, for a side-by-side.

Same blocks (1 s at 25.6 kHz: impulses ringing 6.1 kHz at 87 Hz, shaft tones, noise),
same steps, same parameters:
  welch              scipy.signal.welch, Hann, 4096-sample segments, 50 % overlap
  envelope_spectrum  FFT band-pass (flat band, raised-cosine tapers) -> scipy.signal.hilbert
                     -> squared envelope, mean removed, Hann, rfft
  kurtogram          a straightforward port of Antoni's Fast_Kurtogram (2007): the same
                     filters, scipy.signal.lfilter + decimation by slicing, levels to 6
  whole_chain        cepstral pre-whitening (of the symmetric extension, as the Rust)
                     -> kurtogram -> band -> envelope spectrum -> welch
Prints channels per second (one channel = one 1 s block), single thread, per CPU-second
of this thread (the per-core figure, fair on a shared machine) and per wall-second.
"""
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.signal as sg  # noqa: E402

FS = 25_600.0
N = 25_600
SEGMENT = 4096
OVERLAP = 0.5
MAX_LEVEL = 6


def block(seed):
    rng = np.random.default_rng(seed)
    t = np.arange(N) / FS
    x = 2.0 * np.cos(2 * np.pi * 29.5 * t) + np.cos(2 * np.pi * 590.0 * t + 0.3)
    w = 2 * np.pi * 6100.0
    zeta = 0.03
    wd = w * np.sqrt(1 - zeta**2)
    ring = min(int(13.8 / (zeta * w) * FS), N)
    tr = np.arange(ring) / FS
    pulse = np.exp(-zeta * w * tr) * np.sin(wd * tr)
    start = 0.0
    while int(start) < N:
        i0 = int(round(start))
        m = min(ring, N - i0)
        if m > 0:
            x[i0:i0 + m] += pulse[:m]
        start += FS / 87.0
    return x + rng.normal(0.0, 0.3, N)


# --- Antoni's filter bank --------------------------------------------------------------
n17 = np.arange(17)
H = sg.firwin(17, 0.4, window="hamming") * np.exp(2j * np.pi * n17 * 0.125)
G = np.array([H[15 - k] * (-1.0 if k % 2 == 0 else 1.0) for k in range(16)])
n25 = np.arange(25)
H1 = sg.firwin(25, 0.4 * 2 / 3, window="hamming") * np.exp(2j * np.pi * n25 * 0.25 / 3)
H2 = H1 * np.exp(2j * np.pi * n25 / 6)
H3 = H1 * np.exp(2j * np.pi * n25 / 3)


def kurt(c):
    c = c - c.mean()
    p = np.abs(c) ** 2
    e2 = p.mean()
    if e2 <= 0.0:
        return 0.0
    return (p * p).mean() / e2**2 - (3.0 if np.isrealobj(c) else 2.0)


def kurtogram(x, fs, nlevel=MAX_LEVEL):
    """(levels, rows, (level, band, kurtosis)) of the fast kurtogram."""
    levels, rows = [0.0], [[kurt(x)]]
    cur = [x.astype(complex)]
    for k in range(nlevel):
        nxt, row = [], []
        for b in cur:
            a = sg.lfilter(H, 1, b)[1::2]
            d = sg.lfilter(G, 1, b)[1::2]
            d[0::2] *= -1.0
            row += [kurt(a[16:]), kurt(d[15:])]
            nxt += [a, d]
        levels.append(k + 1.0)
        rows.append(row)
        if k + 2 <= nlevel:
            row = []
            for b in cur:
                for taps in (H1, H2, H3):
                    row.append(kurt(sg.lfilter(taps, 1, b)[2::3][16:]))
            levels.append(k + np.log2(3))
            rows.append(row)
        cur = nxt
    best = max(((lv, i, v) for lv, r in zip(levels, rows) for i, v in enumerate(r)),
               key=lambda c: c[2])
    return levels, rows, best


def best_band(best, fs):
    level, i, _ = best
    bw = fs / 2 ** (level + 1)
    return i * bw, (i + 1) * bw


# --- the rest of the chain -------------------------------------------------------------
def band_mask(n, fs, band):
    low, high = band
    taper = max(0.05 * (high - low), 2 * fs / n)
    f = np.fft.rfftfreq(n, 1 / fs)
    out = np.where(f < low, low - f, np.where(f > high, f - high, 0.0))
    return np.where(out >= taper, 0.0, 0.5 + 0.5 * np.cos(np.pi * out / taper)), taper


def envelope_spectrum(x, fs, band):
    n = len(x)
    mask, taper = band_mask(n, fs, band)
    y = np.fft.irfft(np.fft.rfft(x) * mask, n)
    env = np.abs(sg.hilbert(y)) ** 2
    w = sg.get_window("hann", n)
    spec = np.abs(np.fft.rfft((env - env.mean()) * w)) * 2 / w.sum()
    keep = int((band[1] - band[0] + 2 * taper) / (fs / n)) + 1
    return spec[:keep]


def prewhiten(x):
    """Cepstral pre-whitening IFFT(X / |X|) of the symmetric extension (as the Rust)."""
    n = len(x)
    spec = np.fft.rfft(np.concatenate([x, x[::-1]]))
    mag = np.abs(spec)
    spec = np.where(mag > 1e-12 * mag.max(), spec / np.maximum(mag, 1e-300), 0.0)
    spec[0] = 0.0
    y = np.fft.irfft(spec, 2 * n)[:n]
    y -= y.mean()
    return y * (np.std(x) / np.std(y))


def welch(x):
    f, p = sg.welch(x, FS, window="hann", nperseg=SEGMENT, noverlap=int(SEGMENT * OVERLAP),
                    scaling="spectrum")
    return np.sqrt(2 * p)


def chain(x):
    xw = prewhiten(x)
    _, _, best = kurtogram(xw, FS)
    ses = envelope_spectrum(xw, FS, best_band(best, FS))
    return len(ses) + len(welch(x))


def channels_per_s(blocks, budget, f):
    for b in blocks[:2]:
        f(b)
    wall, cpu = 0.0, 0.0
    for _ in range(3):
        start, cpu_start = time.perf_counter(), time.thread_time()
        count = 0
        while time.perf_counter() - start < budget:
            for b in blocks:
                f(b)
            count += len(blocks)
        wall = max(wall, count / (time.perf_counter() - start))
        cpu = max(cpu, count / max(time.thread_time() - cpu_start, 1e-9))
    return wall, cpu


def main():
    budget = 0.3 if "--quick" in sys.argv else 1.5
    blocks = [block(s) for s in range(4)]
    _, _, best = kurtogram(prewhiten(blocks[0]), FS)
    lo, hi = best_band(best, FS)
    print(f"python: numpy {np.__version__}, scipy {__import__('scipy').__version__}, "
          f"kurtogram max level {MAX_LEVEL}, best band {lo:.0f}..{hi:.0f} Hz (SK {best[2]:.2f})")
    figures = [
        ("welch", channels_per_s(blocks, budget, welch)),
        ("envelope_spectrum",
         channels_per_s(blocks, budget, lambda x: envelope_spectrum(x, FS, (5000.0, 7200.0)))),
        ("kurtogram", channels_per_s(blocks, budget, lambda x: kurtogram(x, FS))),
        ("whole_chain", channels_per_s(blocks, budget, chain)),
    ]
    for name, (wall, cpu) in figures:
        print(f"python {name:<18} {cpu:>9.1f} channels/s per CPU-second  "
              f"({cpu * N / 1e6:.2f} Msamples/s; {wall:.1f} per wall-second)")


if __name__ == "__main__":
    main()
