"""An independent float64 NumPy computation of docs/method.md §4, written from the text (not from
the C++): the spectrum by SVD of the centred window, R2(n) as cumulative shares, zeta their mean,
sigma the mean per-variable population std, xi = ln zeta + eta ln sigma."""
import numpy as np

DEGENERATE_MEAN_VARIANCE = 1e-12  # docs/method.md §4 "Degenerate windows"


def reference_scores(windows, eta):
    """windows (W, H, N) of normalised rows -> (valid, zeta, sigma, xi), NaN where invalid."""
    count, h, n = windows.shape
    valid = np.zeros(count, dtype=bool)
    zeta, sigma, xi = (np.full(count, np.nan) for _ in range(3))
    for w in range(count):
        centred = windows[w] - windows[w].mean(axis=0)
        singular = np.linalg.svd(centred, compute_uv=False)
        spectrum = np.zeros(n)
        spectrum[: len(singular)] = singular**2 / h  # eigenvalues of X^T X / H, descending
        variances = (centred**2).mean(axis=0)
        if not variances.mean() > DEGENERATE_MEAN_VARIANCE:
            continue
        r2 = np.cumsum(spectrum) / spectrum.sum()
        valid[w] = True
        zeta[w] = r2.mean()
        sigma[w] = np.sqrt(variances).mean()
        xi[w] = np.log(zeta[w]) + eta * np.log(sigma[w])
    return valid, zeta, sigma, xi
