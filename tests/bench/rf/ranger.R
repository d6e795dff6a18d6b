# ranger.R: ranger on the bench data (tests/bench/rf.sh).
# usage: Rscript ranger.R train.csv test.csv query.csv trees threads reps mtry model
suppressMessages(library(ranger))
a <- commandArgs(trailingOnly = TRUE)
rd <- function(f) read.csv(f, comment.char = "#")
tr <- rd(a[1]); ts <- rd(a[2]); q <- rd(a[3])
trees <- as.integer(a[4]); threads <- as.integer(a[5])
reps <- as.integer(a[6]); mtry <- as.integer(a[7])
p <- ncol(tr) - 1
names(tr)[p + 1] <- "target"; names(ts)[p + 1] <- "target"
tw <- tc <- pw <- pc <- numeric(0)
oob <- test <- 0
# the peak of one fit (VmHWM, kB), as rfbench.c
hwm <- function() {
	l <- grep("^VmHWM:", readLines("/proc/self/status"), value = TRUE)
	as.numeric(gsub("[^0-9]", "", l))
}
# Seeds: ranger grows tree i of a forest with seed (i + 1) * seed, so
# forests seeded 1, 2, 3, ... share trees (seed 2's are every other one of
# seed 1's ... and 12 appears in six of the first twelve forests) and
# their mean error is that of far fewer independent forests than it
# seems.  Distinct primes above the number of trees give disjoint sets.
is_prime <- function(n) n == 2 || all(n %% 2:max(2, floor(sqrt(n))) != 0)
seeds <- integer(0); s <- trees + 1
while (length(seeds) < reps) {
	if (is_prime(s)) seeds <- c(seeds, s)
	s <- s + 1
}
fit_peak <- -1
test2 <- 0
for (k in seq_len(reps)) {
	t0 <- proc.time()
	rf <- ranger(target ~ ., data = tr, num.trees = trees, mtry = mtry,
	    min.node.size = 1, replace = TRUE, num.threads = threads,
	    seed = seeds[k], oob.error = TRUE)
	d <- proc.time() - t0
	tw <- c(tw, d[["elapsed"]]); tc <- c(tc, d[["user.self"]] + d[["sys.self"]])
	oob <- oob + rf$prediction.error / reps
	e <- mean((predict(rf, ts, num.threads = threads)$predictions -
	    ts$target)^2)
	test <- test + e / reps
	test2 <- test2 + e * e / reps
	if (k == 1) fit_peak <- hwm()
}
for (k in seq_len(min(reps, 3))) {
	t0 <- proc.time()
	pr <- predict(rf, q[, 1:p, drop = FALSE], num.threads = threads)
	d <- proc.time() - t0
	pw <- c(pw, d[["elapsed"]]); pc <- c(pc, d[["user.self"]] + d[["sys.self"]])
}
saveRDS(rf, a[8])
med <- function(v) sort(v)[length(v) %/% 2 + 1]
nodes <- sum(sapply(rf$forest$child.nodeIDs, function(t) length(t[[1]])))
cat(sprintf("train_s=%.4f train_cpu_s=%.4f predict_s=%.4f predict_cpu_s=%.4f oob_mse=%.6g test_mse=%.6g test_se=%.3g nodes=%d model_bytes=%d fit_peak_kb=%.0f\n",
    med(tw), med(tc), med(pw), med(pc), oob, test,
    sqrt(max(test2 - test^2, 0) / reps), nodes,
    file.size(a[8]), fit_peak))
