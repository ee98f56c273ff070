"""Bjontegaard delta rate (VCEG-M33), with RMS distortion as the quality axis.

Quality of a point: D = -20 log10(RMS), RMS relative to the reference's
bounding-box diagonal (a PSNR in dB). Each curve's log rate is fitted as a
cubic polynomial of D (numpy.polyfit, least squares when there are more than
four points), both fits are integrated over the range of D the two curves
share, and the mean difference of log rate over that range gives

    BD-rate = exp(mean(log R_test) - mean(log R_anchor)) - 1   (in %)

Negative: the test codec needs that much less rate than the anchor for the
same distortion, on average over the common range. Run this file to check it
against hand-computed cases.
"""
import math

import numpy as np


def quality(rms):
    """-20 log10(RMS); RMS in units of the diagonal (not x1e-4)."""
    return -20.0 * math.log10(rms)


def _clean(points):
    pts = sorted((float(d), math.log(float(r))) for r, d in points if r > 0 and math.isfinite(d))
    # Equal qualities would make the fit singular: keep the cheaper point.
    out = []
    for d, lr in pts:
        if out and abs(out[-1][0] - d) < 1e-9:
            out[-1] = (d, min(out[-1][1], lr))
        else:
            out.append((d, lr))
    return out


def bd_rate(anchor, test):
    """anchor, test: lists of (rate, quality dB). Returns (BD-rate %, common quality range) or
    (None, reason) when the curves cannot be compared (fewer than 4 points, no overlap)."""
    a, t = _clean(anchor), _clean(test)
    if len(a) < 4 or len(t) < 4:
        return None, "fewer than 4 points"
    lo = max(a[0][0], t[0][0])
    hi = min(a[-1][0], t[-1][0])
    if not hi > lo:
        return None, "no common quality range"
    pa = np.polyfit([d for d, _ in a], [r for _, r in a], 3)
    pt = np.polyfit([d for d, _ in t], [r for _, r in t], 3)
    ia, it = np.polyint(pa), np.polyint(pt)
    mean_a = (np.polyval(ia, hi) - np.polyval(ia, lo)) / (hi - lo)
    mean_t = (np.polyval(it, hi) - np.polyval(it, lo)) / (hi - lo)
    return 100.0 * (math.exp(mean_t - mean_a) - 1.0), (lo, hi)


def _self_test():
    # 1. The test curve is the anchor at half the rate everywhere: exactly -50%.
    qs = [30.0, 34.0, 38.0, 42.0, 46.0]
    anchor = [(math.exp(0.001 * q ** 3 - 0.05 * q * q + q / 3), q) for q in qs]
    half = [(r / 2, q) for r, q in anchor]
    v, rng = bd_rate(anchor, half)
    assert abs(v + 50.0) < 1e-6, v
    assert rng == (30.0, 46.0), rng
    # 2. Hand computed: anchor log R = q/10 on [20, 40]; test log R = q/10 + (q - 30)/20 on [30, 50].
    #    Common range [30, 40]; mean of (q - 30)/20 there = 0.25, so BD-rate = e^0.25 - 1 = 28.4025...%.
    anchor = [(math.exp(q / 10), q) for q in (20.0, 25.0, 30.0, 35.0, 40.0)]
    test = [(math.exp(q / 10 + (q - 30) / 20), q) for q in (30.0, 35.0, 40.0, 45.0, 50.0)]
    v, rng = bd_rate(anchor, test)
    assert abs(v - 100.0 * (math.exp(0.25) - 1.0)) < 1e-6, v
    assert rng == (30.0, 40.0), rng
    # 3. Symmetric: swapping the curves inverts the ratio.
    v2, _ = bd_rate(test, anchor)
    assert abs((1 + v / 100) * (1 + v2 / 100) - 1) < 1e-9, (v, v2)
    # 4. Not comparable.
    assert bd_rate(anchor[:3], test)[0] is None
    assert bd_rate([(math.exp(q / 10), q) for q in (1.0, 2.0, 3.0, 4.0)], test)[0] is None
    # 5. quality(): RMS 1e-4 of the diagonal is 80 dB.
    assert abs(quality(1e-4) - 80.0) < 1e-12
    print("bdrate.py: self test passed")


if __name__ == "__main__":
    _self_test()
