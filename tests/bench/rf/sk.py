# sk.py: scikit-learn's RandomForestRegressor on the bench data (tests/bench/rf.sh).
# usage: python3 sk.py train.csv test.csv query.csv trees threads reps mtry model
import pickle, os, resource, sys, time
import numpy as np
from sklearn.ensemble import RandomForestRegressor

def load(path, p=None):
    a = np.loadtxt(path, delimiter=",", skiprows=1, comments="#", ndmin=2)
    return a

tr, ts, q = load(sys.argv[1]), load(sys.argv[2]), load(sys.argv[3])
trees, threads, reps, mtry = (int(v) for v in sys.argv[4:8])
p = tr.shape[1] - 1
X, y = tr[:, :p], tr[:, p]
tw, tc, pw, pc = [], [], [], []
oob = test = test2 = 0.0
for k in range(reps):
    rf = RandomForestRegressor(n_estimators=trees, min_samples_leaf=1,
        max_features=mtry, bootstrap=True, oob_score=True, n_jobs=threads,
        random_state=k + 1)
    t0, c0 = time.perf_counter(), time.process_time()
    rf.fit(X, y)
    tw.append(time.perf_counter() - t0); tc.append(time.process_time() - c0)
    oob += float(np.mean((rf.oob_prediction_ - y) ** 2)) / reps
    e = float(np.mean((rf.predict(ts[:, :p]) - ts[:, p]) ** 2))
    test += e / reps
    test2 += e * e / reps
    if k == 0:  # the peak of one fit (kB on Linux), as rfbench.c
        fit_peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
for k in range(min(reps, 3)):
    t0, c0 = time.perf_counter(), time.process_time()
    rf.predict(q[:, :p])
    pw.append(time.perf_counter() - t0); pc.append(time.process_time() - c0)
with open(sys.argv[8], "wb") as f:
    pickle.dump(rf, f, protocol=pickle.HIGHEST_PROTOCOL)
nodes = sum(e.tree_.node_count for e in rf.estimators_)
med = lambda v: sorted(v)[len(v) // 2]
print("train_s=%.4f train_cpu_s=%.4f predict_s=%.4f predict_cpu_s=%.4f "
      "oob_mse=%.6g test_mse=%.6g test_se=%.3g nodes=%d model_bytes=%d fit_peak_kb=%d" % (
      med(tw), med(tc), med(pw), med(pc), oob, test,
      (max(test2 - test * test, 0) / reps) ** 0.5, nodes,
      os.path.getsize(sys.argv[8]), fit_peak))
