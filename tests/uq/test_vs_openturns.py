"""srths-uq against OpenTURNS 1.27 on identical training data (160 train / 40 validation runs).

Run with the pinned environment: `$(scripts/venv) -m pytest tests/uq`.
Each case writes a problem file, fits OpenTURNS' sparse LARS PCE (several total degrees, the
best kept) and its universal Kriging (quadratic trend, ellipsoidal Matern 5/2, ML), then runs
`cargo run --release -p srths-uq --example compare` on the same file and checks:
- srths-uq's sparse PCE validation error <= OpenTURNS' best LARS PCE + 0.005;
- both log-likelihood functions agree up to a constant, and at srths-uq's optimum OpenTURNS'
  own reduced log-likelihood is at least its value at OpenTURNS' optimum minus 1e-3.
"""
import json
import os
import subprocess
import sys

import numpy as np
import openturns as ot
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import ot_reference  # noqa: E402

TABLE1 = [(0.762, 0.1524), (0.635, 0.127), (1000.0, 200.0), (0.05, 0.01), (978.0, 195.6), (60.11, 12.022)]


def power_product(x):
    a = np.array([0.5, -2.5, 1.0, -0.3, -0.2, 0.1])
    return np.prod(x ** a, axis=1)


def synthetic_x1(x):
    lb, lc, m, z, kx, kw = x.T
    return (1.5e-4 * (lc / 0.635) ** 2.4 * (m / 1000.0) ** 0.9 * (lb / 0.762) ** 0.25
            * (z / 0.05) ** -0.1 * (kx / 978.0) ** -0.05 * (1.0 + 0.05 * np.sin(kw / 60.11 * 3.0)))


def problem(fun, seed, n=200, n_train=160):
    specs = [{"kind": "lognormal", "mean": m, "std": s} for m, s in TABLE1]
    dist = ot.JointDistribution([ot_reference.marginal(s) for s in specs])
    ot.RandomGenerator.SetSeed(seed)
    x = np.asarray(ot.LHSExperiment(dist, n).generate())
    y = fun(x)
    return {"inputs": specs, "train_x": x[:n_train].tolist(), "train_y": y[:n_train].tolist(),
            "valid_x": x[n_train:].tolist(), "valid_y": y[n_train:].tolist(),
            "pce_degrees": [2, 3, 4, 5, 6], "q_norm": 1.0, "kriging": True, "eval_points": 0}


def run_rust(prob_path, out_path, ot_path):
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    compare = os.path.join(target, "release", "examples", "compare")
    assert os.path.isfile(compare), (f"{compare} is missing: build it with "
                                     "`cargo build --release -p srths-uq --example compare`")
    subprocess.run([compare, prob_path, out_path, ot_path], cwd=ROOT, check=True)
    return json.load(open(out_path))


def ot_reduced_log_likelihood(prob, theta_list):
    xa = np.asarray(prob["train_x"])
    xs = ot.Sample((xa - xa.mean(axis=0)) / xa.std(axis=0, ddof=1))
    y = ot.Sample([[v] for v in prob["train_y"]])
    dim = xa.shape[1]
    algo = ot.KrigingAlgorithm(xs, y, ot.MaternModel([1.0] * dim, [1.0], 2.5),
                               ot.QuadraticBasisFactory(dim).build())
    llf = algo.getReducedLogLikelihoodFunction()
    return [float(llf(t)[0]) for t in theta_list]


@pytest.mark.parametrize("name,fun,seed", [("power_product", power_product, 3),
                                           ("synthetic_x1", synthetic_x1, 11)])
def test_against_openturns(tmp_path, name, fun, seed):
    prob = problem(fun, seed)
    p_prob = str(tmp_path / "problem.json")
    p_ot = str(tmp_path / "ot.json")
    json.dump(prob, open(p_prob, "w"))
    subprocess.run([sys.executable, os.path.join(HERE, "ot_reference.py"), p_prob, p_ot], check=True)
    ref = json.load(open(p_ot))
    mine = run_rust(p_prob, str(tmp_path / "rust.json"), p_ot)
    ot_pce = ref["pce_best"]["validation_error"]
    rs_pce = mine["pce"]["validation_error"]
    print(f"\n{name}: PCE validation error srths-uq {rs_pce:.3e} (degree {mine['pce']['degree']}, "
          f"q {mine['pce']['q_norm']}), OpenTURNS best {ot_pce:.3e} (degree {ref['pce_best']['degree']})")
    assert rs_pce <= ot_pce + 0.005

    k = mine["kriging"]
    th_ot = ref["kriging"]["theta"]
    ot_at_ot, ot_at_mine = ot_reduced_log_likelihood(prob, [th_ot, k["theta"]])
    print(f"{name}: Kriging log-likelihood srths-uq {k['log_likelihood']:.4f} at its optimum, "
          f"{k['log_likelihood_at_ot_theta']:.4f} at OpenTURNS' optimum; OpenTURNS' reduced "
          f"log-likelihood {ot_at_mine:.4f} at srths-uq's optimum, {ot_at_ot:.4f} at its own; "
          f"validation error srths-uq {k['validation_error']:.3e}, OpenTURNS "
          f"{ref['kriging']['validation_error']:.3e}")
    # the same function up to an additive constant
    assert abs((k["log_likelihood"] - k["log_likelihood_at_ot_theta"]) - (ot_at_mine - ot_at_ot)) \
        < 1e-6 * max(1.0, abs(ot_at_ot))
    assert ot_at_mine >= ot_at_ot - 1e-3
    assert k["log_likelihood"] >= k["log_likelihood_at_ot_theta"] - 1e-3
