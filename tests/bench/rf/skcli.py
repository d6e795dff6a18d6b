# skcli.py: scikit-learn's prediction beside rf-predict's (tests/bench/rf.sh).
# usage: python3 skcli.py fit train.csv trees mtry model
#        python3 skcli.py time model query.csv out.csv
# fit: one forest (seed 1, one thread), pickled to model.  time: one
# round, printed as predict_s, predict_cpu_s (predict on the query rows
# already in memory: the yardstick) and cli_s, cli_cpu_s (the way
# a command line goes: load the pickle, read the CSV, predict, write a
# CSV; the interpreter's start and imports are not counted).
import pickle, sys, time
import numpy as np
from sklearn.ensemble import RandomForestRegressor

if sys.argv[1] == "fit":
    tr = np.loadtxt(sys.argv[2], delimiter=",", skiprows=1, comments="#",
        ndmin=2)
    p = tr.shape[1] - 1
    rf = RandomForestRegressor(n_estimators=int(sys.argv[3]),
        min_samples_leaf=1, max_features=int(sys.argv[4]), bootstrap=True,
        n_jobs=1, random_state=1)
    rf.fit(tr[:, :p], tr[:, p])
    with open(sys.argv[5], "wb") as f:
        pickle.dump(rf, f, protocol=pickle.HIGHEST_PROTOCOL)
    sys.exit(0)
t0, c0 = time.perf_counter(), time.process_time()
with open(sys.argv[2], "rb") as f:
    rf = pickle.load(f)
x = np.loadtxt(sys.argv[3], delimiter=",", skiprows=1, ndmin=2)
h = rf.predict(x)
np.savetxt(sys.argv[4], np.column_stack((x, h)), fmt="%.17g", delimiter=",")
cw, cc = time.perf_counter() - t0, time.process_time() - c0
t0, c0 = time.perf_counter(), time.process_time()
rf.predict(x)
print("predict_s=%.4f predict_cpu_s=%.4f cli_s=%.4f cli_cpu_s=%.4f" % (
    time.perf_counter() - t0, time.process_time() - c0, cw, cc))
