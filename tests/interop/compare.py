"""Agreement of two runs: per signal, the largest difference relative to the signal's peak."""

import numpy as np

#: The structure outputs compared in every test.
STRUCTURE_OUTPUTS = ["x[1]", "x[2]", "x[3]", "v[1]", "v[2]", "v[3]", "a[1]", "a[2]", "a[3]"]


def relative_differences(actual, expected, names) -> dict[str, float]:
    """max_k |actual_k - expected_k| / max_k |expected_k| for every signal in `names`.

    Fails when a reference signal is identically zero (a comparison against zero would be
    vacuous) or when the lengths differ."""
    result = {}
    for name in names:
        a = np.asarray(actual[name], dtype=np.float64)
        e = np.asarray(expected[name], dtype=np.float64)
        assert a.shape == e.shape, f"{name}: {a.shape[0]} samples against {e.shape[0]} in the reference"
        peak = np.max(np.abs(e))
        assert peak > 0.0, f"{name}: the reference signal is identically zero"
        result[name] = float(np.max(np.abs(a - e)) / peak)
    return result


def assert_agree(actual, expected, names, tolerance: float, what: str) -> dict[str, float]:
    """Asserts every relative difference is at most `tolerance`; prints them all."""
    diffs = relative_differences(actual, expected, names)
    summary = ", ".join(f"{name} {d:.3g}" for name, d in diffs.items())
    print(f"{what}: max relative differences {summary}")
    worst = max(diffs, key=diffs.get)
    assert diffs[worst] <= tolerance, (
        f"{what}: {worst} differs by {diffs[worst]:.3g} of its peak (tolerance {tolerance:g}); all: {summary}"
    )
    return diffs
