"""OpenTURNS (pinned 1.27) reference fits on the same data as srths-uq.

Usage: python ot_reference.py problem.json result.json

problem.json: {"inputs": [{"kind": "lognormal"|"normal"|"uniform", ...}, ...],
               "train_x": [[...]], "train_y": [...], "valid_x": [[...]], "valid_y": [...],
               "pce_degrees": [1, ..], "q_norm": 1.0, "kriging": true, "eval_points": 1000000,
               "eval_seed": 1}
result.json: sparse LARS PCE (per degree: validation error, fit seconds; the best), universal
Kriging with a quadratic trend and an ellipsoidal Matern 5/2 kernel on inputs standardised
exactly as srths-uq does (sample mean, sample std with n - 1): optimal scale, reduced
log-likelihood, validation error, fit seconds; seconds to evaluate both on eval_points points.
"""
import json
import sys
import time

import numpy as np
import openturns as ot


def marginal(spec):
    kind = spec["kind"]
    if kind == "lognormal":
        return ot.LogNormalMuSigma(spec["mean"], spec["std"], 0.0).getDistribution()
    if kind == "normal":
        return ot.Normal(spec["mean"], spec["std"])
    if kind == "uniform":
        return ot.Uniform(spec["lower"], spec["upper"])
    raise ValueError(f"unknown distribution kind {kind}")


def rel_error(y, yhat):
    y = np.asarray(y)
    yhat = np.asarray(yhat)
    return float(np.sum((y - yhat) ** 2) / np.sum((y - y.mean()) ** 2))


def fit_pce(dist, x, y, xv, yv, degree, q):
    dim = dist.getDimension()
    polys = []
    for i in range(dim):
        m = dist.getMarginal(i)
        if m.getName() == "Uniform" or isinstance(m, ot.Uniform):
            polys.append(ot.LegendreFactory())
        else:
            polys.append(ot.HermiteFactory())
    enum = ot.HyperbolicAnisotropicEnumerateFunction(dim, q)
    basis = ot.OrthogonalProductPolynomialFactory(polys, enum)
    size = enum.getBasisSizeFromTotalDegree(degree)
    t = time.perf_counter()
    c = time.process_time()
    sel = ot.LeastSquaresMetaModelSelectionFactory(ot.LARS(), ot.CorrectedLeaveOneOut())
    proj = ot.LeastSquaresStrategy(x, y, sel)
    algo = ot.FunctionalChaosAlgorithm(x, y, dist, ot.FixedStrategy(basis, size), proj)
    algo.run()
    res = algo.getResult()
    secs = time.perf_counter() - t
    cpu = time.process_time() - c
    mm = res.getMetaModel()
    err = rel_error(np.asarray(yv).ravel(), np.asarray(mm(xv)).ravel())
    return res, secs, cpu, err, size


def main():
    prob = json.load(open(sys.argv[1]))
    dist = ot.JointDistribution([marginal(s) for s in prob["inputs"]])
    x = ot.Sample(prob["train_x"])
    y = ot.Sample([[v] for v in prob["train_y"]])
    xv = ot.Sample(prob["valid_x"])
    yv = prob["valid_y"]
    out = {"openturns": ot.__version__, "pce": []}
    best = None
    for deg in prob.get("pce_degrees", [1, 2, 3, 4, 5, 6]):
        res, secs, cpu, err, size = fit_pce(dist, x, y, xv, yv, deg, prob.get("q_norm", 1.0))
        out["pce"].append({"degree": deg, "candidate_size": size, "fit_seconds": secs, "fit_cpu_seconds": cpu,
                           "validation_error": err,
                           "terms": res.getIndices().getSize()})
        if best is None or err < best[2]:
            best = (res, secs, err, deg, cpu)
    out["pce_best"] = {"degree": best[3], "validation_error": best[2], "fit_seconds": best[1],
                       "fit_cpu_seconds": best[4]}
    n_eval = prob.get("eval_points", 0)
    if n_eval:
        dist_eval = ot.JointDistribution([marginal(s) for s in prob["inputs"]])
        ot.RandomGenerator.SetSeed(prob.get("eval_seed", 1))
        big = dist_eval.getSample(n_eval)
        mm = best[0].getMetaModel()
        t = time.perf_counter()
        c = time.process_time()
        mm(big)
        out["pce_eval_seconds"] = time.perf_counter() - t
        out["pce_eval_cpu_seconds"] = time.process_time() - c
    if prob.get("kriging", True):
        xa = np.asarray(prob["train_x"])
        shift = xa.mean(axis=0)
        scale = xa.std(axis=0, ddof=1)
        xs = ot.Sample((xa - shift) / scale)
        dim = xa.shape[1]
        cov = ot.MaternModel([1.0] * dim, [1.0], 2.5)
        trend = ot.QuadraticBasisFactory(dim).build()
        t = time.perf_counter()
        c = time.process_time()
        algo = ot.KrigingAlgorithm(xs, y, cov, trend)
        algo.run()
        kres = algo.getResult()
        secs = time.perf_counter() - t
        cpu = time.process_time() - c
        theta = list(kres.getCovarianceModel().getScale())
        llf = algo.getReducedLogLikelihoodFunction()
        mm = kres.getMetaModel()
        xvs = ot.Sample((np.asarray(prob["valid_x"]) - shift) / scale)
        out["kriging"] = {
            "theta": theta,
            "amplitude": list(kres.getCovarianceModel().getAmplitude()),
            "reduced_log_likelihood": float(llf(theta)[0]),
            "validation_error": rel_error(np.asarray(yv), np.asarray(mm(xvs)).ravel()),
            "fit_seconds": secs,
            "fit_cpu_seconds": cpu,
        }
        if n_eval:
            bigs = ot.Sample((np.asarray(big) - shift) / scale)
            t = time.perf_counter()
            c = time.process_time()
            mm(bigs)
            out["kriging"]["eval_seconds"] = time.perf_counter() - t
            out["kriging"]["eval_cpu_seconds"] = time.process_time() - c
    json.dump(out, open(sys.argv[2], "w"), indent=1)


if __name__ == "__main__":
    main()
