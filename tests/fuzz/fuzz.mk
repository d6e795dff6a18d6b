# Fuzz targets (libFuzzer through clang), included by the top Makefile.
#   make fuzz              every target for FUZZ_RUNS executions
#   make fuzz-build        build them only (into build-fuzz/)
#   make fuzz-csv ...      one target; FUZZ_ARGS adds libFuzzer options
# The lib sources are compiled again with the fuzzer's flags into
# $(FZ)/lib; tests/fuzz/ci.sh is the short bounded pass CI runs.

FZ        = build-fuzz
FZCC      = clang
FZSAN     = -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
# IBUFSZ: the CSV reader refills its buffer every 7 bytes, so that every
# buffer-boundary case is reached by small inputs
FZCFLAGS  = -g -O1 -fno-omit-frame-pointer $(FZSAN) -std=c11 $(PARTS:%=-Ilib/%) \
            -Itests/fuzz -DVERSION=\"$(VERSION)\" -DIBUFSZ=7
FUZZ_RUNS = 1000000
FUZZ_ARGS =
, = ,
FZTARGETS = $(sort $(patsubst tests/fuzz/fuzz-%.c,%,$(wildcard tests/fuzz/fuzz-*.c)))
FZBIN     = $(FZTARGETS:%=$(FZ)/fuzz-%)
FZLIBOBJ  = $(LIBSRC:lib/%.c=$(FZ)/lib/%.o)
# what the library allocates and opens goes through the harness
FZREDEF   = $(foreach s,malloc calloc realloc free fopen fclose,--redefine-sym $(s)=fz_$(s))
FZOPTS    = -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1

.PHONY: fuzz fuzz-build fuzz-clean $(FZTARGETS:%=fuzz-%)
.PRECIOUS: $(FZ)/lib/%.o $(FZ)/harness.o $(FZ)/scn.o $(FZ)/seeds/%.stamp $(FZ)/%.dict

fuzz-build: $(FZBIN)

fuzz: $(FZTARGETS:%=fuzz-%)

$(FZ)/lib/%.o: lib/%.c $(HDR)
	@mkdir -p $(@D)
	$(FZCC) $(FZCFLAGS) -c -o $@.tmp $<
	objcopy $(FZREDEF) $@.tmp $@ && rm -f $@.tmp

# the harness is not coverage-instrumented: its own branches are not
# features of the library
$(FZ)/harness.o: tests/fuzz/harness.c tests/fuzz/harness.h $(HDR)
	@mkdir -p $(@D)
	$(FZCC) $(subst fuzzer$(,),,$(FZCFLAGS)) -c -o $@ $<

$(FZ)/fuzz-%: tests/fuzz/fuzz-%.c $(FZ)/harness.o $(FZLIBOBJ) tests/fuzz/harness.h $(HDR)
	$(FZCC) $(FZCFLAGS) -o $@ $< $(FZ)/harness.o $(FZLIBOBJ) -lm -lpthread

# The scenario reader is static in lib/mvem/mvemscn.c: scn.c includes that
# file and exports it, and replaces mvemscn.o in this target.
$(FZ)/scn.o: tests/fuzz/scn.c lib/mvem/mvemscn.c $(HDR)
	@mkdir -p $(@D)
	$(FZCC) $(FZCFLAGS) -c -o $@.tmp $<
	objcopy $(FZREDEF) $@.tmp $@ && rm -f $@.tmp

$(FZ)/fuzz-scenario: tests/fuzz/fuzz-scenario.c $(FZ)/harness.o $(FZ)/scn.o $(FZLIBOBJ) tests/fuzz/harness.h $(HDR)
	$(FZCC) $(FZCFLAGS) -o $@ $< $(FZ)/harness.o $(FZ)/scn.o \
	    $(filter-out $(FZ)/lib/mvem/mvemscn.o,$(FZLIBOBJ)) -lm -lpthread

# Seed corpus: shipped data and test inputs (tests/fuzz/seeds), then the
# regression inputs; libFuzzer adds what it finds to $(FZ)/corpus/NAME.
# (the model seeds are trained by rf-train, hence $(BIN))
$(FZ)/seeds/%.stamp: tests/fuzz/seeds $(wildcard lib/*/*.def) $(BIN)
	@mkdir -p $(@D)
	B=$(B) sh tests/fuzz/seeds $* $(FZ)/seeds/$* && touch $@

$(FZ)/%.dict: tests/fuzz/seeds
	@mkdir -p $(@D)
	sh tests/fuzz/seeds -d $* $@

$(FZTARGETS:%=fuzz-%): fuzz-%: $(FZ)/fuzz-% $(FZ)/seeds/%.stamp $(FZ)/%.dict
	@mkdir -p $(FZ)/corpus/$* $(FZ)/artifacts/$*
	$(FZ)/fuzz-$* $(FZOPTS) -runs=$(FUZZ_RUNS) -dict=$(FZ)/$*.dict \
	    -artifact_prefix=$(FZ)/artifacts/$*/ $(FUZZ_ARGS) \
	    $(FZ)/corpus/$* $(FZ)/seeds/$* $(wildcard tests/fuzz/regress/$*)

fuzz-clean:
	rm -rf $(FZ)

clean: fuzz-clean
