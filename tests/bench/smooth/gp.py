# gp.py: the Gaussian-process anchor of the smooth bench (scikit-learn).
# usage: python3 gp.py data folds > predictions
# data: "x1 x2 y" lines; folds: "row rep fold" lines (from smoothcv).
# Kernel given explicitly: constant x anisotropic Matern 5/2 + white
# noise, inputs scaled to [0, 1] on the training fold, y normalised,
# 5 optimiser restarts.  Writes "gp,rep,row,pred" lines.
import sys
import warnings
import numpy as np
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

warnings.filterwarnings("ignore")
d = np.loadtxt(sys.argv[1])
f = np.loadtxt(sys.argv[2], dtype=int)
x, y = d[:, :2], d[:, 2]
for rep in sorted(set(f[:, 1])):
    fold = f[f[:, 1] == rep][:, 2]
    for k in sorted(set(fold)):
        tr, te = fold != k, fold == k
        lo, hi = x[tr].min(0), x[tr].max(0)
        s = np.where(hi > lo, hi - lo, 1)
        kern = ConstantKernel(1.0, (1e-3, 1e3)) * \
            Matern([0.3, 0.3], (1e-3, 1e2), nu=2.5) + \
            WhiteKernel(1e-3, (1e-8, 1e0))
        gp = GaussianProcessRegressor(kern, normalize_y=True,
                                      n_restarts_optimizer=5, random_state=rep)
        gp.fit((x[tr] - lo) / s, y[tr])
        p = gp.predict((x[te] - lo) / s)
        for i, v in zip(np.nonzero(te)[0], p):
            print("gp,%d,%d,%.17g" % (rep, i, v))
