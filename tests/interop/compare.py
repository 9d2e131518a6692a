"""Agreement of two runs, signal by signal.

Real signals: the largest difference relative to the expected signal's peak. Integer and Boolean
signals: exact equality (the difference reported is 0 or 1).
"""

import numpy as np

def relative_differences(actual, expected, names, allow_zero=False) -> dict[str, float]:
    """max_k |actual_k - expected_k| / max_k |expected_k| for every Real signal in `names`,
    0 or 1 (equal or not) for Integer and Boolean ones.

    A Real expected signal that is identically zero fails unless `allow_zero` (then the actual
    one must be exactly zero too); different lengths fail."""
    result = {}
    for name in names:
        e = np.asarray(expected[name])
        a = np.asarray(actual[name])
        assert a.shape == e.shape, f"{name}: {a.shape[0]} samples against {e.shape[0]} expected"
        if not np.issubdtype(e.dtype, np.floating):
            result[name] = float(not np.array_equal(a.astype(e.dtype), e))
            continue
        peak = np.max(np.abs(e))
        if peak == 0.0:
            assert allow_zero, f"{name}: the expected signal is identically zero (a vacuous comparison)"
            result[name] = float(np.max(np.abs(a)) != 0.0)
            continue
        result[name] = float(np.max(np.abs(a - e)) / peak)
    return result


def assert_agree(actual, expected, names, tolerance: float, what: str, allow_zero=False) -> dict[str, float]:
    """Asserts every difference of `relative_differences` is at most `tolerance`; prints them."""
    diffs = relative_differences(actual, expected, names, allow_zero)
    summary = ", ".join(f"{name} {d:.3g}" for name, d in diffs.items())
    print(f"{what}: max relative differences {summary}")
    worst = max(diffs, key=diffs.get)
    assert diffs[worst] <= tolerance, (
        f"{what}: {worst} differs by {diffs[worst]:.3g} of its peak (tolerance {tolerance:g}); all: {summary}"
    )
    return diffs
