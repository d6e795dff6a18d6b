# mvem toolchain: one static library under small CSV/TSV filters.
# GNU make.  `make help` lists the targets.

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
CPPFLAGS = -Ilib -DVERSION=\"$(VERSION)\"
LDLIBS   = -lm -lpthread
ALLCFLAGS = $(WARN) $(WERROR) $(CFLAGS)

B        = build
LIBSRC   = $(sort $(wildcard lib/*.c))
LIBOBJ   = $(LIBSRC:lib/%.c=$(B)/lib/%.o)
HDR      = $(wildcard lib/*.h lib/*.def)
LIB      = $(B)/libmvem.a
TOOLS    = $(sort $(patsubst cmd/%.c,%,$(wildcard cmd/*.c)))
BIN      = $(TOOLS:%=$(B)/bin/%)
UNITSRC  = $(sort $(wildcard tests/unit/test-*.c))
UNIT     = $(UNITSRC:tests/unit/%.c=$(B)/tests/%)
HELPERS  = $(patsubst tests/%.c,$(B)/tests/%,$(wildcard tests/*.c))
MAN1     = $(sort $(wildcard man/*.1))
MAN5     = $(sort $(wildcard man/*.5))

.PHONY: all check sanitize figures bench install uninstall clean help lint-man
.DELETE_ON_ERROR:

all: $(BIN)

$(B)/lib/%.o: lib/%.c $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -c -o $@ $<

$(LIB): $(LIBOBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $(LIBOBJ)

$(B)/bin/%: cmd/%.c $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

$(B)/tests/%: tests/unit/%.c tests/unit/unit.h $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Itests/unit $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

$(B)/tests/%: tests/%.c $(LIB) $(HDR)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(ALLCFLAGS) -o $@ $< $(LIB) $(LDFLAGS) $(LDLIBS)

# The whole suite: unit tests, tool cases, man-page lint and examples.
# T=tool runs one tool's cases only.
check: $(BIN) $(UNIT) $(HELPERS)
	@sh tests/run -b $(B) $(T)

# The suite again under AddressSanitizer and UndefinedBehaviorSanitizer,
# in a build tree of its own.
sanitize:
	$(MAKE) B=build-san CFLAGS="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
	    LDFLAGS="-fsanitize=address,undefined" check

# The paper's pipeline on the shipped data (make -j2 figures works).
# Every stage writes $@.tmp and renames it, so a failed stage leaves nothing
# that looks complete.
OUT = out
PE  = data/paper-engine
TNO = data/tno-40t

figures: $(OUT)/paper-eta.csv $(OUT)/tno-eta.csv

$(OUT)/paper-eta.csv: $(PE)/universal.csv $(PE)/engine.conf $(B)/bin/eta-calc
	@mkdir -p $(@D)
	$(B)/bin/eta-calc -e $(PE)/engine.conf $(PE)/universal.csv > $@.tmp && mv $@.tmp $@

$(OUT)/tno-eta.csv: $(TNO)/universal.csv $(TNO)/engine.conf $(TNO)/full-load.csv $(B)/bin/eta-calc
	@mkdir -p $(@D)
	$(B)/bin/eta-calc -e $(TNO)/engine.conf $(TNO)/universal.csv > $@.tmp && mv $@.tmp $@

bench: $(BIN)
	@sh tests/bench/run -b $(B) $(BENCH)

# Fuzz targets (libFuzzer through clang): tests/fuzz/fuzz.mk.
-include tests/fuzz/fuzz.mk

install: $(BIN)
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(MANDIR)/man5
	for t in $(TOOLS); do cp -f $(B)/bin/$$t $(DESTDIR)$(BINDIR)/$$t && \
	    chmod 755 $(DESTDIR)$(BINDIR)/$$t; done
	for m in $(MAN1); do cp -f $$m $(DESTDIR)$(MANDIR)/man1/ && \
	    chmod 644 $(DESTDIR)$(MANDIR)/man1/$${m#man/}; done
	for m in $(MAN5); do cp -f $$m $(DESTDIR)$(MANDIR)/man5/ && \
	    chmod 644 $(DESTDIR)$(MANDIR)/man5/$${m#man/}; done

uninstall:
	for t in $(TOOLS); do rm -f $(DESTDIR)$(BINDIR)/$$t; done
	for m in $(MAN1); do rm -f $(DESTDIR)$(MANDIR)/man1/$${m#man/}; done
	for m in $(MAN5); do rm -f $(DESTDIR)$(MANDIR)/man5/$${m#man/}; done

clean:
	rm -rf build build-san out

help:
	@echo "make              build the tools into $(B)/bin"
	@echo "make figures      run the paper's pipeline on data/ into out/ (figures, report)"
	@echo "make check        run the test suite (T=tool for one tool's cases)"
	@echo "make sanitize     run the test suite under ASan and UBSan"
	@echo "make bench        speed and memory benchmarks against the references (BENCH=name for one)"
	@echo "make fuzz         run every fuzz target for a fixed number of runs"
	@echo "make install      install tools and man pages under PREFIX=$(PREFIX) (DESTDIR too)"
	@echo "make uninstall    remove what install put there"
	@echo "make clean        remove build trees and out/"
	@echo "tools: $(TOOLS)"
