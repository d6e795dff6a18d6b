# mvem toolchain: one static library under small CSV/TSV filters.
# GNU make 4.3 or later (the figures rules use grouped targets, &:).
# `make help` lists the targets.

ifeq ($(filter grouped-target,$(.FEATURES)),)
$(error GNU make 4.3 or later is needed (grouped targets); this is make $(MAKE_VERSION))
endif

VERSION  = 0.1.0
PREFIX   = /usr/local
BINDIR   = $(PREFIX)/bin
MANDIR   = $(PREFIX)/share/man
CC       = cc
CFLAGS   = -O2 -g
WARN     = -std=c11 -pedantic -Wall -Wextra -Wshadow -Wundef -Wwrite-strings \
           -Wstrict-prototypes -Wmissing-prototypes -Wold-style-definition \
           -Wdouble-promotion -Wformat=2 -Wcast-qual -Wvla
WERROR   =
PARTS    = base forest engine mvem plot
CPPFLAGS = $(PARTS:%=-Ilib/%) -DVERSION=\"$(VERSION)\"
# -lpthread: C11 <threads.h> is in glibc's libpthread before glibc 2.34
# (in libc from 2.34, where -lpthread names an empty library; musl: libc).
LDLIBS   = -lm -lpthread
# No fused multiply-add behind the code's back: golden outputs are byte-exact
# (gcc's ISO mode already contracts nothing; clang would, on FMA machines).
FPFLAGS  = -ffp-contract=off
ALLCFLAGS = $(WARN) $(WERROR) $(FPFLAGS) $(CFLAGS)

# The engine model's evaluation and its RK4 stages read back at once what
# was just stored; vector loads over two scalar stores (and paired stores
# read back one by one) stall store-to-load forwarding: without vectors
# the 600 s scenario of tests/bench/mvem.sh takes about 4 % less time.
NOVEC    = -fno-tree-vectorize -fno-tree-slp-vectorize

B        = build
LIBSRC   = $(sort $(wildcard lib/*/*.c))
LIBOBJ   = $(LIBSRC:lib/%.c=$(B)/lib/%.o)
HDR      = $(wildcard lib/*/*.h lib/*/*.def)
LIB      = $(B)/libmvem.a
TOOLS    = $(sort $(patsubst cmd/%.c,%,$(wildcard cmd/*.c)))
BIN      = $(TOOLS:%=$(B)/bin/%)
UNITSRC  = $(sort $(wildcard tests/unit/test-*.c))
UNIT     = $(UNITSRC:tests/unit/%.c=$(B)/tests/%)
HELPERS  = $(patsubst tests/%.c,$(B)/tests/%,$(wildcard tests/*.c))
MAN1     = $(sort $(wildcard man/*.1))
MAN5     = $(sort $(wildcard man/*.5))
MAN7     = $(sort $(wildcard man/*.7))

.PHONY: all check regen sanitize figures engines bench install uninstall clean help lint-man
.DELETE_ON_ERROR:

all: $(BIN)

$(B)/lib/%.o: lib/%.c $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c -o $@ $<

$(B)/lib/mvem/mvem.o $(B)/lib/mvem/mvemint.o: ALLCFLAGS += $(NOVEC)

$(LIB): $(LIBOBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $(LIBOBJ)

$(B)/bin/%: cmd/%.c $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

$(B)/tests/%: tests/unit/%.c $(wildcard tests/unit/*.h) $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Itests/unit $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

$(B)/tests/%: tests/%.c $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

# The whole suite: unit tests, tool cases, man-page lint and examples.
# T=tool runs one tool's cases only, T=tool/case one case (tests/README).
check: $(BIN) $(UNIT) $(HELPERS)
	@sh tests/run -b $(B) $(T)

# Rewrite the expected out, err and status of the case T=tool/case.
regen: $(BIN) $(HELPERS)
	@sh tests/run -b $(B) -r $(T)

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer,
# in a build tree of its own.
sanitize:
	$(MAKE) B=build-san CFLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
	    LDFLAGS="-fsanitize=address,undefined" check

# The shipped engine files, written by mvem-fit from each base file and
# its measured points (data/engines.list); the seeded 20 % hold-out is the
# one rf-train draws from the same rows.
MVEMFIT  = $(B)/bin/mvem-fit
FITOPT   = --holdout 0.2
engines: $(MVEMFIT)
	@grep -v '^#' data/engines.list | while read base pts out; do \
	    echo "mvem-fit $(FITOPT) -e data/$$base data/$$pts > data/$$out"; \
	    $(MVEMFIT) $(FITOPT) -e data/$$base data/$$pts > data/$$out.tmp && \
	    mv data/$$out.tmp data/$$out || { rm -f data/$$out.tmp; exit 1; }; \
	done

# The paper's pipeline on the shipped data (make -j2 figures works).
# Every stage writes $@.tmp and renames it, so a failed stage leaves nothing
# that looks complete; each rule names the tools and data it reads.
OUT      = out
PE       = data/paper-engine
TNO      = data/tno-40t
ETACALC  = $(B)/bin/eta-calc
RFTRAIN  = $(B)/bin/rf-train
RFPRED   = $(B)/bin/rf-predict
BSFCGRID = $(B)/bin/bsfc-grid
SVGPLOT  = $(B)/bin/svg-plot
MVEMSIM  = $(B)/bin/mvem-sim
SYN      = Paper engine: SYNTHETIC stand-in data, not measured (the paper published none)
RFOPT    = -x n_rpm,pe_kw -y eta_i --holdout 0.2
GRID     = --speed 800:1500:20 --power 20:660:20 --min-load 0.1
TNOGRID  = --speed 560:2000:40 --power 10:360:10 --min-load 0.05
TNOCAP   = TNO HDV test-bed engine, VECTO 40t demo: MEASURED map (EUPL, data/tno-40t)
FIGURES  = $(OUT)/fig3.svg $(OUT)/fig4.svg $(OUT)/fig5.svg $(OUT)/fig7.svg \
           $(OUT)/fig8.svg $(OUT)/fig9.svg $(OUT)/fig9-smooth.svg $(OUT)/fig10.svg \
           $(OUT)/fig10-error.svg \
           $(OUT)/transient.svg $(OUT)/tno-map.svg $(OUT)/tno-measured.svg \
           $(OUT)/airpath.svg $(OUT)/tno-fig10.svg

figures: $(FIGURES) $(OUT)/report.md

# Efficiency stage (Eq. 3-4, 11-13).
$(OUT)/paper-eta.csv: $(PE)/universal.csv $(PE)/engine.conf $(ETACALC)
	@mkdir -p $(@D)
	$(ETACALC) -e $(PE)/engine.conf $(PE)/universal.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/tno-eta.csv: $(TNO)/universal.csv $(TNO)/engine.conf $(TNO)/full-load.csv $(ETACALC)
	@mkdir -p $(@D)
	$(ETACALC) -e $(TNO)/engine.conf $(TNO)/universal.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# The forest with the paper's settings (100 trees, minleaf 1) on a seeded 8:2
# split: model, split rows (set, eta_i_pred) and the key,value report.
$(OUT)/eta.rf $(OUT)/paper-split.csv $(OUT)/paper-train.csv &: $(OUT)/paper-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) -o $(OUT)/eta.rf --split-out $(OUT)/paper-split.csv \
	    $(OUT)/paper-eta.csv > $(OUT)/paper-train.csv.tmp && \
	    mv $(OUT)/paper-train.csv.tmp $(OUT)/paper-train.csv

# Beside it, not instead: rf-train --smooth on the same split (its kind,
# penalties and kernel chosen on OOB error), for Fig. 9, Fig. 10 and the
# report.
$(OUT)/eta-smooth.rf $(OUT)/paper-train-smooth.csv &: $(OUT)/paper-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) --smooth -o $(OUT)/eta-smooth.rf $(OUT)/paper-eta.csv \
	    > $(OUT)/paper-train-smooth.csv.tmp && \
	    mv $(OUT)/paper-train-smooth.csv.tmp $(OUT)/paper-train-smooth.csv

$(OUT)/tno.rf $(OUT)/tno-split.csv $(OUT)/tno-train.csv &: $(OUT)/tno-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) -o $(OUT)/tno.rf --split-out $(OUT)/tno-split.csv \
	    $(OUT)/tno-eta.csv > $(OUT)/tno-train.csv.tmp && \
	    mv $(OUT)/tno-train.csv.tmp $(OUT)/tno-train.csv

# Fig. 3: OOB error against the number of trees; Fig. 4: against minleaf.
$(OUT)/fig3.csv: $(OUT)/paper-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) -n 300 --oob-curve $(OUT)/paper-eta.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig4.csv: $(OUT)/paper-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) --sweep minleaf=1:20 $(OUT)/paper-eta.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig3.svg: $(OUT)/fig3.csv $(SVGPLOT)
	$(SVGPLOT) line -x trees -y oob_mse --vline 100=paper --legend none \
	    --title 'Fig. 3: OOB error against the number of trees' \
	    --caption '$(SYN). 8:2 split, minleaf 1.' $(OUT)/fig3.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig4.svg: $(OUT)/fig4.csv $(SVGPLOT)
	$(SVGPLOT) line -x minleaf -y oob_mse --style oob_mse=line,markers --vline 1=paper \
	    --legend none --title 'Fig. 4: OOB error against the minimum leaf size' \
	    --caption '$(SYN). 100 trees, 8:2 split.' $(OUT)/fig4.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Fig. 5: predicted against measured eta_i (OOB for training rows).
$(OUT)/fig5.svg: $(OUT)/paper-split.csv $(SVGPLOT)
	$(SVGPLOT) scatter -x eta_i -y eta_i_pred -g set --ref y=x \
	    --title 'Fig. 5: predicted against measured indicated efficiency' \
	    --caption '$(SYN). Training rows: OOB predictions; test rows: held out.' \
	    $(OUT)/paper-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Fig. 7: BSFC measured and predicted (Eq. 4 inverted) along the test speeds.
$(OUT)/paper-bsfc-pred.csv: $(OUT)/paper-eta.csv $(OUT)/eta.rf $(RFPRED) $(ETACALC)
	$(RFPRED) -m $(OUT)/eta.rf $(OUT)/paper-eta.csv | \
	    $(ETACALC) -e $(PE)/engine.conf --inverse --eta eta_i_pred --suffix _pred > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig7.svg: $(OUT)/paper-bsfc-pred.csv $(SVGPLOT)
	awk -F, '/^#/ || NR == 1 || !h { if (!/^#/) h = 1; print; next } \
	    { for (s = 800; s <= 1500; s += 100) if (($$1 - s) ^ 2 < 100 && s != 900 && s != 1100 && s != 1300) { print; break } }' \
	    $(OUT)/paper-bsfc-pred.csv | \
	$(SVGPLOT) line -x pe_kw -y bsfc_g_kwh,bsfc_g_kwh_pred -g n_rpm --group-step 100 \
	    --style bsfc_g_kwh=markers,label=measured --style bsfc_g_kwh_pred=line,label=predicted \
	    --title 'Fig. 7: BSFC measured and predicted by the forest along each speed' \
	    --caption '$(SYN).' > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Fig. 8 and 9: the BSFC map over the full-load envelope.
$(OUT)/paper-grid.csv: $(OUT)/eta.rf $(PE)/engine.conf $(PE)/full-load.csv $(BSFCGRID)
	$(BSFCGRID) -e $(PE)/engine.conf -m $(OUT)/eta.rf $(GRID) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/paper-grid-measured.csv: $(PE)/universal.csv $(PE)/engine.conf $(PE)/full-load.csv $(BSFCGRID)
	@mkdir -p $(@D)
	$(BSFCGRID) -e $(PE)/engine.conf --measured $(PE)/universal.csv $(GRID) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig8.svg: $(OUT)/paper-grid.csv $(SVGPLOT)
	$(SVGPLOT) surface -x n_rpm -y pe_kw -z bsfc_g_kwh \
	    --title 'Fig. 8: BSFC surface predicted by the forest' \
	    --caption '$(SYN).' $(OUT)/paper-grid.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Fig. 9 of either forest: its iso-BSFC lines over the measured ones.
FIG9     = $(SVGPLOT) contour -x n_rpm -y pe_kw -z bsfc_g_kwh \
           --levels 198,200,203,206,210,215,220,230,240,260,290 \
           --envelope $(PE)/full-load.csv --overlay $(OUT)/paper-grid-measured.csv \
           --overlay-label measured

$(OUT)/fig9.svg: $(OUT)/paper-grid.csv $(OUT)/paper-grid-measured.csv $(PE)/full-load.csv $(SVGPLOT)
	$(FIG9) --label 'predicted (forest)' \
	    --title 'Fig. 9: iso-BSFC lines, predicted over measured' \
	    --caption '$(SYN).' $(OUT)/paper-grid.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/paper-grid-smooth.csv: $(OUT)/eta-smooth.rf $(PE)/engine.conf $(PE)/full-load.csv $(BSFCGRID)
	$(BSFCGRID) -e $(PE)/engine.conf -m $(OUT)/eta-smooth.rf $(GRID) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig9-smooth.svg: $(OUT)/paper-grid-smooth.csv $(OUT)/paper-grid-measured.csv $(PE)/full-load.csv $(SVGPLOT)
	$(FIG9) --label 'predicted (smooth forest)' \
	    --title 'Fig. 9 with the smooth forest: iso-BSFC lines, predicted over measured' \
	    --caption '$(SYN). rf-train --smooth on the same split: kind, penalties and kernel chosen on OOB error.' \
	    $(OUT)/paper-grid-smooth.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# The measured TNO engine beside the synthetic one: the forest's BSFC map
# over the measured map's iso-lines, and the measured map alone, both
# inside the engine's full-load curve.
$(OUT)/tno-grid.csv: $(OUT)/tno.rf $(TNO)/engine.conf $(TNO)/full-load.csv $(BSFCGRID)
	$(BSFCGRID) -e $(TNO)/engine.conf -m $(OUT)/tno.rf $(TNOGRID) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/tno-map.svg: $(OUT)/tno-grid.csv $(TNO)/universal.csv $(TNO)/full-load.csv $(SVGPLOT)
	$(SVGPLOT) contour -x n_rpm -y pe_kw -z bsfc_g_kwh --envelope $(TNO)/full-load.csv \
	    --label 'predicted (forest)' --overlay $(TNO)/universal.csv --overlay-label measured \
	    --title 'TNO engine: iso-BSFC lines, forest over the measured points' \
	    --caption '$(TNOCAP). Forest: 100 trees, minleaf 1, on an 8:2 split of the 82 points.' \
	    $(OUT)/tno-grid.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/tno-measured.svg: $(TNO)/universal.csv $(TNO)/full-load.csv $(SVGPLOT)
	@mkdir -p $(@D)
	$(SVGPLOT) contour -x n_rpm -y pe_kw -z bsfc_g_kwh --envelope $(TNO)/full-load.csv \
	    --label measured --title 'TNO engine: the measured BSFC map' \
	    --caption '$(TNOCAP). Iso-lines over the triangulated test-bed points.' \
	    $(TNO)/universal.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Fig. 10: the engine model on the load characteristics, speed imposed, with
# the Method 1 map (built from the forest's training rows) and the forest.
$(OUT)/eta-map.csv: $(OUT)/paper-split.csv $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --build-map -e $(PE)/engine.conf $(OUT)/paper-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/loadchar-map.csv: $(OUT)/eta-map.csv $(OUT)/paper-split.csv $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --load-char -j 2 -e $(PE)/engine.conf --eta map:$(OUT)/eta-map.csv \
	    $(OUT)/paper-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/loadchar-rf.csv: $(OUT)/eta.rf $(OUT)/paper-split.csv $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --load-char -j 2 -e $(PE)/engine.conf --eta rf:$(OUT)/eta.rf \
	    $(OUT)/paper-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/loadchar-rf-smooth.csv: $(OUT)/eta-smooth.rf $(OUT)/paper-split.csv $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --load-char -j 2 -e $(PE)/engine.conf --eta rf:$(OUT)/eta-smooth.rf \
	    $(OUT)/paper-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Both methods side by side, one row per operating point; Method 2 with the
# paper's forest (rf) and with the smooth forest (rfs).
$(OUT)/fig10.csv: $(OUT)/loadchar-map.csv $(OUT)/loadchar-rf.csv $(OUT)/loadchar-rf-smooth.csv
	awk -F, -v a=$(OUT)/loadchar-rf.csv -v b=$(OUT)/loadchar-rf-smooth.csv \
	    'FNR == 1 { for (i = 1; i <= NF; i++) c[$$i] = i; next } \
	    FILENAME == a { rf[FNR] = $$c["bsfc_sim_g_kwh"]; rfe[FNR] = $$c["err_pct"]; next } \
	    FILENAME == b { rfs[FNR] = $$c["bsfc_sim_g_kwh"]; rfse[FNR] = $$c["err_pct"]; next } \
	    FNR == 2 { print "n_line_rpm,pe_kw,bsfc_meas_g_kwh,bsfc_map_g_kwh,bsfc_rf_g_kwh,bsfc_rfs_g_kwh," \
	      "err_map_pct,err_rf_pct,err_rfs_pct,set" } \
	    { print $$c["n_line_rpm"] "," $$c["pe_kw"] "," $$c["bsfc_meas_g_kwh"] "," $$c["bsfc_sim_g_kwh"] "," \
	      rf[FNR] "," rfs[FNR] "," $$c["err_pct"] "," rfe[FNR] "," rfse[FNR] "," $$c["set"] }' \
	    $(OUT)/loadchar-rf.csv $(OUT)/loadchar-rf-smooth.csv $(OUT)/loadchar-map.csv > $@.tmp && \
	    mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig10.svg: $(OUT)/fig10.csv $(SVGPLOT)
	$(SVGPLOT) line -x pe_kw -y bsfc_meas_g_kwh,bsfc_map_g_kwh,bsfc_rf_g_kwh,bsfc_rfs_g_kwh --facet n_line_rpm \
	    --free-x --band-pct 5 --style bsfc_meas_g_kwh=markers,band,label='measured (5 % band)' \
	    --style bsfc_map_g_kwh=dashed,label='Method 1 (map)' \
	    --style bsfc_rf_g_kwh=line,label='Method 2 (forest)' \
	    --style bsfc_rfs_g_kwh=dotted,label='Method 2 (smooth forest)' --width 1000 --height 680 \
	    --title 'Fig. 10: simulated against measured BSFC on the load characteristics' \
	    --caption '$(SYN). Speed imposed; steady state per point.' \
	    $(OUT)/fig10.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig10-error.svg: $(OUT)/fig10.csv $(SVGPLOT)
	$(SVGPLOT) line -x pe_kw -y err_map_pct,err_rf_pct,err_rfs_pct --facet n_line_rpm --free-x --yrange -6:6 \
	    --style err_map_pct=dashed,markers,label='Method 1 (map)' \
	    --style err_rf_pct=line,markers,label='Method 2 (forest)' \
	    --style err_rfs_pct=dotted,markers,label='Method 2 (smooth forest)' --width 1000 --height 680 \
	    --ylabel 'BSFC error, simulated - measured [%]' \
	    --title 'Fig. 10: BSFC simulation error of the two methods' \
	    --caption '$(SYN). The paper: Method 2 within 5 %, Method 1 up to 5.96 %.' \
	    $(OUT)/fig10.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fig10-summary.md: $(OUT)/loadchar-map.csv $(OUT)/loadchar-rf.csv $(OUT)/loadchar-rf-smooth.csv \
    $(MVEMSIM) data/report.sh
	sh data/report.sh -s $(MVEMSIM) $(OUT) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# The air path mvem-fit calibrated (data/paper-engine/engine.conf is its
# output, make engines): measured against simulated boost, lambda, exhaust
# temperature and turbocharger speed, fitted and held-out points apart; and
# the fit report of every shipped engine (data/engines.list).
$(OUT)/paper-fit-points.csv: $(PE)/base.conf $(PE)/universal.csv $(PE)/full-load.csv $(MVEMFIT)
	@mkdir -p $(@D)
	$(MVEMFIT) $(FITOPT) -e $(PE)/base.conf --points $@ $(PE)/universal.csv > /dev/null

$(OUT)/airpath.csv: $(OUT)/paper-fit-points.csv
	awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; i++) c[$$i] = i; \
	    print "quantity,measured,simulated,set"; next } \
	    { s = $$c["set"] == "train" ? "fitted" : "held out"; \
	      print "boost [bar]", $$c["p_im_bar"], $$c["p_im_bar_sim"], s; \
	      print "excess-air ratio", $$c["lambda"], $$c["lambda_sim"], s; \
	      print "exhaust before the turbine [C]", $$c["t_em_c"], $$c["t_em_c_sim"], s; \
	      print "turbocharger speed [r/min]", $$c["n_tc_rpm"], $$c["n_tc_rpm_sim"], s }' \
	    $(OUT)/paper-fit-points.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/airpath.svg: $(OUT)/airpath.csv $(SVGPLOT)
	$(SVGPLOT) scatter -x measured -y simulated -g set --facet quantity --free-x --free-y \
	    --ref y=x --width 900 --height 700 \
	    --title 'The air path calibrated by mvem-fit: simulated against measured' \
	    --caption '$(SYN). Steady states at the measured fuel; 20 % of the points held out of the fit.' \
	    $(OUT)/airpath.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/fit-reports.csv: data/engines.list $(MVEMFIT)
	@mkdir -p $(@D)
	@echo "engine,key,value" > $@.tmp
	@grep -v '^#' data/engines.list | while read base pts out; do \
	    $(MVEMFIT) $(FITOPT) -e data/$$base --report $@.one data/$$pts > /dev/null && \
	    sed -n "2,\$$s|^|$$out,|p" $@.one >> $@.tmp || { rm -f $@.tmp $@.one; exit 1; }; \
	done; rm -f $@.one; mv $@.tmp $@

# Fig. 10 on the measured TNO map: the engine model with the forest
# (Method 2) on the speed lines the map has most points on; the air path is
# mvem-fit's scaled one (the map has no air-path data).
TNOLINES = --speeds 1300,1600,1900 --speed-tol 25
$(OUT)/tno-loadchar.csv: $(OUT)/tno.rf $(OUT)/tno-split.csv $(TNO)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --load-char $(TNOLINES) -e $(TNO)/engine.conf --eta rf:$(OUT)/tno.rf \
	    $(OUT)/tno-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# and beside it with the smooth forest (rf-train --smooth, the same split)
$(OUT)/tno-smooth.rf: $(OUT)/tno-eta.csv $(RFTRAIN)
	$(RFTRAIN) $(RFOPT) --smooth -o $@ $(OUT)/tno-eta.csv > /dev/null

$(OUT)/tno-loadchar-smooth.csv: $(OUT)/tno-smooth.rf $(OUT)/tno-split.csv $(TNO)/engine.conf $(MVEMSIM)
	$(MVEMSIM) --load-char $(TNOLINES) -e $(TNO)/engine.conf --eta rf:$(OUT)/tno-smooth.rf \
	    $(OUT)/tno-split.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# One row per point: Method 2 with the paper's forest (rf) and the smooth
# forest (rfs).
$(OUT)/tno-fig10.csv: $(OUT)/tno-loadchar.csv $(OUT)/tno-loadchar-smooth.csv
	awk -F, -v b=$(OUT)/tno-loadchar-smooth.csv \
	    'FNR == 1 { for (i = 1; i <= NF; i++) c[$$i] = i; next } \
	    FILENAME == b { rfs[FNR] = $$c["bsfc_sim_g_kwh"]; rfse[FNR] = $$c["err_pct"]; next } \
	    FNR == 2 { print "n_line_rpm,pe_kw,bsfc_meas_g_kwh,bsfc_rf_g_kwh,bsfc_rfs_g_kwh,err_rf_pct,err_rfs_pct,set" } \
	    { print $$c["n_line_rpm"] "," $$c["pe_kw"] "," $$c["bsfc_meas_g_kwh"] "," $$c["bsfc_sim_g_kwh"] "," \
	      rfs[FNR] "," $$c["err_pct"] "," rfse[FNR] "," $$c["set"] }' \
	    $(OUT)/tno-loadchar-smooth.csv $(OUT)/tno-loadchar.csv > $@.tmp && \
	    mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/tno-fig10.svg: $(OUT)/tno-fig10.csv $(SVGPLOT)
	$(SVGPLOT) line -x pe_kw -y bsfc_meas_g_kwh,bsfc_rf_g_kwh,bsfc_rfs_g_kwh --facet n_line_rpm --free-x \
	    --band-pct 5 --style bsfc_meas_g_kwh=markers,band,label='measured (5 % band)' \
	    --style bsfc_rf_g_kwh=line,markers,label='Method 2 (forest)' \
	    --style bsfc_rfs_g_kwh=dotted,label='Method 2 (smooth forest)' --width 1000 --height 420 \
	    --title 'Fig. 10 on a measured map: simulated against measured BSFC, TNO engine' \
	    --caption '$(TNOCAP). Speed imposed; forests on an 8:2 split; air path scaled by mvem-fit.' \
	    $(OUT)/tno-fig10.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Transients with the forest in the loop: a torque step sequence on the dyno
# and a propeller-law acceleration from idle; one figure of stacked panels
# (speed, boost, lambda, exhaust temperature) over a shared time axis.
SCN = $(PE)/scenarios
$(OUT)/transient-load-step.csv: $(SCN)/load-step.csv $(OUT)/eta.rf $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) -e $(PE)/engine.conf --eta rf:$(OUT)/eta.rf --interval 0.05 \
	    $(SCN)/load-step.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/transient-prop-accel.csv: $(SCN)/prop-accel.csv $(OUT)/eta.rf $(PE)/engine.conf $(MVEMSIM)
	$(MVEMSIM) -e $(PE)/engine.conf --eta rf:$(OUT)/eta.rf --load-mode propeller \
	    --interval 0.05 $(SCN)/prop-accel.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# Both runs in one table with a `scenario` column.
$(OUT)/transient.csv: $(OUT)/transient-load-step.csv $(OUT)/transient-prop-accel.csv
	awk -F, 'FNR == 1 { if (NR == 1) print $$0 ",scenario"; next } \
	    { print $$0 "," (FILENAME ~ /load-step/ ? "dyno torque steps 50-75-100-0 % at 1500 r/min" : \
	      "propeller law from 900 to 1500 r/min") }' \
	    $(OUT)/transient-load-step.csv $(OUT)/transient-prop-accel.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

$(OUT)/transient.svg: $(OUT)/transient.csv $(SVGPLOT)
	$(SVGPLOT) line -x t_s -y n_rpm,p_im_bar,lambda,t_em_c -g scenario --stack \
	    --width 900 --height 820 \
	    --title 'Transients with the forest in the loop: speed, boost, excess-air ratio, exhaust temperature' \
	    --caption '$(SYN). mvem-sim, RK4, scenarios in $(SCN).' \
	    $(OUT)/transient.csv > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

# The numbers: the paper's beside ours, for the paper engine and the TNO map.
$(OUT)/report.md: data/report.sh $(OUT)/paper-train.csv $(OUT)/paper-train-smooth.csv \
    $(OUT)/tno-train.csv $(OUT)/fig3.csv \
    $(OUT)/fig4.csv $(OUT)/fig10-summary.md $(OUT)/fit-reports.csv $(OUT)/tno-fig10.csv
	sh data/report.sh $(OUT) > $@.tmp && mv $@.tmp $@ || { rm -f $@.tmp; false; }

bench: $(BIN)
	@sh tests/bench/run -b $(B) $(BENCH)

# Fuzz targets (libFuzzer through clang): tests/fuzz/fuzz.mk.
-include tests/fuzz/fuzz.mk

install: $(BIN)
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5 \
	    $(DESTDIR)$(MANDIR)/man7
	for t in $(TOOLS); do cp -f $(B)/bin/$$t $(DESTDIR)$(BINDIR)/$$t && \
	    chmod 755 $(DESTDIR)$(BINDIR)/$$t; done
	for m in $(MAN1); do cp -f $$m $(DESTDIR)$(MANDIR)/man1/ && \
	    chmod 644 $(DESTDIR)$(MANDIR)/man1/$${m#man/}; done
	for m in $(MAN5); do cp -f $$m $(DESTDIR)$(MANDIR)/man5/ && \
	    chmod 644 $(DESTDIR)$(MANDIR)/man5/$${m#man/}; done
	for m in $(MAN7); do cp -f $$m $(DESTDIR)$(MANDIR)/man7/ && \
	    chmod 644 $(DESTDIR)$(MANDIR)/man7/$${m#man/}; done

uninstall:
	for t in $(TOOLS); do rm -f $(DESTDIR)$(BINDIR)/$$t; done
	for m in $(MAN1); do rm -f $(DESTDIR)$(MANDIR)/man1/$${m#man/}; done
	for m in $(MAN5); do rm -f $(DESTDIR)$(MANDIR)/man5/$${m#man/}; done
	for m in $(MAN7); do rm -f $(DESTDIR)$(MANDIR)/man7/$${m#man/}; done

clean:
	rm -rf build build-clang build-san build-fuzz out

help:
	@echo "make              build the tools into $(B)/bin"
	@echo "make figures      run the paper's pipeline on data/ into out/ (figures of both engines, report)"
	@echo "make check        run the test suite (T=tool or T=tool/case for part of it)"
	@echo "make regen        rewrite the expected files of the case T=tool/case"
	@echo "make sanitize     run the test suite under ASan and UBSan"
	@echo "make bench        benchmarks against the references (BENCH=rf, smooth, ... for one)"
	@echo "make fuzz         run every fuzz target for a fixed number of runs"
	@echo "make install      install tools and man pages under PREFIX=$(PREFIX) (DESTDIR too)"
	@echo "make uninstall    remove what install put there"
	@echo "make clean        remove build trees and out/"
	@echo "tools: $(TOOLS)"
