# gam.R: the thin-plate GAM anchor of the smooth bench (R mgcv).
# usage: Rscript gam.R data folds > predictions
# gam(y ~ s(n, p), method = "REML") per fold; writes "gam,rep,row,pred".
suppressMessages(library(mgcv))
a <- commandArgs(TRUE)
d <- read.table(a[1], col.names = c("n", "p", "y"))
f <- read.table(a[2], col.names = c("row", "rep", "fold"))
for (r in sort(unique(f$rep))) {
	fo <- f$fold[f$rep == r]
	for (k in sort(unique(fo))) {
		g <- gam(y ~ s(n, p), data = d[fo != k, ], method = "REML")
		te <- which(fo == k)
		p <- predict(g, d[te, ])
		cat(sprintf("gam,%d,%d,%.17g\n", r, te - 1, p), sep = "")
	}
}
