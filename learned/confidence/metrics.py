"""Scores of a per-pixel predictor of flow correctness: AUROC, reliability bins, calibration."""
import numpy as np
from scipy.stats import rankdata


def auroc(score, label):
    """Area under the ROC curve of `score` (higher = more likely correct) for boolean labels:
    the probability that a random correct pixel scores above a random wrong one (ties count
    half; Mann-Whitney U)."""
    score = np.asarray(score, np.float64).ravel()
    label = np.asarray(label, bool).ravel()
    pos, neg = int(label.sum()), int((~label).sum())
    if pos == 0 or neg == 0:
        return float("nan")
    ranks = rankdata(score)
    return float((ranks[label].sum() - pos * (pos + 1) / 2) / (pos * neg))


def reliability(prob, label, bins=10):
    """Per equal-width probability bin: count, mean predicted probability, observed rate; and
    the expected calibration error (count-weighted |predicted - observed|)."""
    prob = np.asarray(prob, np.float64).ravel()
    label = np.asarray(label, bool).ravel()
    idx = np.minimum((prob * bins).astype(int), bins - 1)
    rows = []
    ece = 0.0
    for b in range(bins):
        m = idx == b
        n = int(m.sum())
        if n == 0:
            rows.append({"bin": b, "count": 0, "predicted": None, "observed": None})
            continue
        pr, ob = float(prob[m].mean()), float(label[m].mean())
        ece += n / prob.size * abs(pr - ob)
        rows.append({"bin": b, "count": n, "predicted": pr, "observed": ob})
    return rows, float(ece)


class LogisticCalibration:
    """P(correct) = sigmoid(a * x + b) for a scalar predictor x (e.g. log1p of an error),
    fitted by Newton's method on the log-likelihood; used to turn the classical predictors
    into probabilities on the synthetic validation set for the reliability comparison."""

    def fit(self, x, label, iterations=50):
        x = np.asarray(x, np.float64).ravel()
        y = np.asarray(label, np.float64).ravel()
        X = np.stack([x, np.ones_like(x)], 1)
        w = np.zeros(2)
        for _ in range(iterations):
            p = 1 / (1 + np.exp(-np.clip(X @ w, -30, 30)))
            g = X.T @ (y - p)
            H = (X * (p * (1 - p))[:, None]).T @ X + 1e-9 * np.eye(2)
            step = np.linalg.solve(H, g)
            w += step
            if np.abs(step).max() < 1e-10:
                break
        self.a, self.b = float(w[0]), float(w[1])
        return self

    def __call__(self, x):
        return 1 / (1 + np.exp(-np.clip(self.a * np.asarray(x, np.float64) + self.b, -30, 30)))
