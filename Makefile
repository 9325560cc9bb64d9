# gyroflume: numerical wave flume for ships with gyrostabilisers.
#   make            build build/gyroflume (installs missing Debian packages when root)
#   make run        build and run the default tug case (cases/tug.cfg) into out/tug/
#                   (run.h5, run_gyro_off.h5 and the hydro.h5 cache out/tug/cache/)
#   make test       build and run the whole test suite (cmocka; the benchmarks are built, not run)
#   make test SANITIZE=1   the same under AddressSanitizer + UndefinedBehaviorSanitizer, less
#                   the tests of tests/heavy.txt (each says why; they run in the plain pass)
#   make bench      speed and memory figures (never part of the tests)
#   make test-slurm  gyroflume batch --slurm on a one-node Slurm it starts (root; tests/slurm_batch.sh)
#   make fuzz [FUZZ_RUNS=n] [FUZZ_TIME=s]   every reader's fuzz harness (tests/fuzz/fuzz_*.c) under
#                   libFuzzer with ASan + UBSan (clang), FUZZ_RUNS executions (10000000) or
#                   FUZZ_TIME seconds (600) each, whichever first; docs/FUZZING.md
#   make install PREFIX=/usr/local [DESTDIR=...]   the binary, its data, docs, man page, bash
#                   completion, the static library with its headers and pkg-config file
#   make uninstall PREFIX=/usr/local [DESTDIR=...]
# Sources are found by wildcard: every .c under mesh/ bodies/ solver/*/ cases/ postproc/
# goes into the library; tests/test_*.c are cmocka programs; tests/bench_*.c benchmarks.

VERSION  := 0.4.0
GIT_REV  := $(shell git describe --always --dirty --abbrev=7 2>/dev/null || echo unknown)
PREFIX   ?= /usr/local
SANITIZE ?= 0
WERROR   ?= 1
CC       ?= cc

ifeq ($(FUZZ),1)
# the library for the fuzz harnesses: clang, instrumented for libFuzzer (linked by `make fuzz`)
BUILD    ?= build-fuzz
CC       := clang-14
OPT      := -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all \
            -Wno-unknown-warning-option -Wno-pass-failed -include tests/fuzz/clang_compat.h
else ifeq ($(SANITIZE),1)
BUILD    ?= build-san
OPT      := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
else
BUILD    ?= build
OPT      := -O2 -g -march=x86-64-v2
endif

# MPI + ScaLAPACK (solver/mpi/; docs/MPI.md): on when Open MPI and ScaLAPACK for it are
# installed (.ci/packages.txt lists them, so `make` installs them as root); `make MPI=0` builds
# without (into build-nompi/): the binary then refuses more than one rank (exit 6).
MPI_FOUND := $(shell pkg-config --exists ompi-c 2>/dev/null && [ -e /usr/lib/x86_64-linux-gnu/libscalapack-openmpi.so ] && echo 1 || echo 0)
MPI      ?= $(MPI_FOUND)
ifeq ($(MPI),1)
MPI_CFLAGS := -DGF_HAVE_MPI=1 $(shell pkg-config --cflags ompi-c 2>/dev/null)
MPI_LIBS   := -lscalapack-openmpi $(shell pkg-config --libs ompi-c 2>/dev/null)
else
MPI_CFLAGS := -DGF_HAVE_MPI=0
MPI_LIBS   :=
ifeq ($(BUILD),build)
BUILD    := build-nompi
endif
endif

PKG_CFLAGS := $(shell pkg-config --cflags hdf5-serial libconfig cmocka 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs hdf5-serial libconfig 2>/dev/null)
CFLAGS   += -std=c11 -D_GNU_SOURCE $(OPT) -fopenmp -Wall -Wextra -Wno-format-truncation $(if $(filter 1,$(WERROR)),-Werror) \
            -I. -I/usr/include/suitesparse -I/usr/include/x86_64-linux-gnu/openblas-openmp $(PKG_CFLAGS) \
            -DGF_SOURCE_DIR='"$(CURDIR)"'
LDLIBS   += $(PKG_LIBS) $(MPI_LIBS) -lgmsh -lumfpack -lklu -lamd -lsuitesparseconfig -lopenblas -lz -lm
LDFLAGS  += -fopenmp $(filter -fsanitize%,$(OPT))
ifeq ($(FUZZ),1)
# The Green function's tables and series (all of solver/green but the line reader) without
# libFuzzer's comparison tracing: their integer comparisons are loop bounds and table indices,
# not the input's bytes, and tracing them was half of a finite-depth set-up's time. Their edges
# are still counted and ASan + UBSan still check them.
$(patsubst %.c,$(BUILD)/obj/%.o,$(filter-out solver/green/green_line.c,$(wildcard solver/green/*.c))): \
  CFLAGS += -fno-sanitize-coverage=trace-cmp
endif

LIB_SRC   := $(filter-out solver/cli/main.c,$(wildcard mesh/*.c bodies/*.c solver/*/*.c cases/*.c postproc/*.c))
LIB_OBJ   := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TEST_SRC  := $(wildcard tests/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_HELP := $(wildcard tests/support/*.c)
TEST_HOBJ := $(TEST_HELP:%.c=$(BUILD)/obj/%.o)
BENCH_SRC := $(wildcard tests/bench_*.c)
BENCH_BIN := $(BENCH_SRC:tests/%.c=$(BUILD)/tests/%)
FUZZ_SRC  := $(wildcard tests/fuzz/fuzz_*.c)
FUZZ_NAME := $(FUZZ_SRC:tests/fuzz/fuzz_%.c=%)
REPLAY_BIN := $(FUZZ_NAME:%=$(BUILD)/fuzz-replay/%)
FUZZ_TIME ?= 600
FUZZ_RUNS ?= 10000000
DEPS_OK   := $(BUILD)/.deps-ok

.PHONY: all deps run test bench fuzz test-slurm install uninstall clean FORCE _all _run _test _bench _test-slurm _install
# Each goal checks the packages first, then hands over to a second make (its name with a leading
# underscore), which reads the pkg-config flags and the MPI switch (hence the build folder) of
# what is installed by then: on a fresh machine the first make started before they were.
all: $(DEPS_OK)
	@$(MAKE) --no-print-directory _all
_all: $(BUILD)/gyroflume

deps: $(DEPS_OK)
$(DEPS_OK): .ci/packages.txt .ci/install-deps.sh .ci/install-paraview-python.sh
	@sh .ci/install-deps.sh
	@mkdir -p $(BUILD) && touch $@

# Everything depends on the package check, so a fresh Debian machine needs only `make`.
# pkg-config flags are read when make starts; if packages were just installed the
# recursive call picks them up.
$(BUILD)/obj/%.o: %.c $(DEPS_OK)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

# Only the objects of solver/mpi/ see mpi.h and the MPI switch.
$(BUILD)/obj/solver/mpi/%.o: CFLAGS += $(MPI_CFLAGS)

# The version and the source revision go into solver/base/version.o alone (everything else asks
# gf_version() and gf_source_revision()); the stamp file is rewritten only when one of them
# changes, so that this one object is rebuilt then and never goes stale (make does not rebuild
# objects when a -D value changes).
REV_STAMP := $(BUILD)/source-revision
$(shell mkdir -p $(BUILD) && { [ "$$(cat $(REV_STAMP) 2>/dev/null)" = "$(VERSION) $(GIT_REV)" ] || echo "$(VERSION) $(GIT_REV)" > $(REV_STAMP); })
$(BUILD)/obj/solver/base/version.o: $(REV_STAMP)
$(BUILD)/obj/solver/base/version.o: CFLAGS += -DGF_VERSION='"$(VERSION)"' -DGF_GIT_REV='"$(GIT_REV)"'

$(BUILD)/libgyroflume.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/gyroflume: $(BUILD)/obj/solver/cli/main.o $(BUILD)/libgyroflume.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_HOBJ) $(BUILD)/libgyroflume.a
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lcmocka

# Each fuzz harness replayed by a plain main() (tests/fuzz/replay_main.c) with the project's
# compiler: `make test` runs it over the harness's seeds and regression inputs.
$(BUILD)/fuzz-replay/%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(BUILD)/obj/tests/fuzz/replay_main.o $(BUILD)/libgyroflume.a
	@mkdir -p $(dir $@)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# The libFuzzer binaries (FUZZ=1 builds: the library and the harness instrumented, linked with
# the fuzzer's main). --as-needed: a harness loads only the shared libraries its reader calls
# (the case reader libconfig, not gmsh and its 130 dependencies), and LeakSanitizer, which
# libFuzzer runs after every input that leaves a block unfreed (libconfig's parser does on some
# syntax errors, tests/lsan.supp), scans the writable data of every library loaded.
$(BUILD)/fuzz/%: $(BUILD)/obj/tests/fuzz/fuzz_%.o $(BUILD)/libgyroflume.a
	@mkdir -p $(dir $@)
	$(CC) $(subst fuzzer-no-link,fuzzer,$(LDFLAGS)) -Wl,--as-needed -o $@ $^ $(LDLIBS)

# Every harness for FUZZ_RUNS executions or FUZZ_TIME seconds, whichever first, two at a time
# (tests/fuzz/run_fuzz.sh; docs/FUZZING.md).
fuzz: $(DEPS_OK)
	@$(if $(FUZZ_NAME),,echo "make fuzz: no tests/fuzz/fuzz_*.c" >&2; exit 2)
	@sh .ci/install-deps.sh .ci/packages-fuzz.txt
	@$(MAKE) --no-print-directory FUZZ=1 BUILD=build-fuzz $(FUZZ_NAME:%=build-fuzz/fuzz/%)
	@FUZZ_TIME=$(FUZZ_TIME) FUZZ_RUNS=$(FUZZ_RUNS) sh tests/fuzz/run_fuzz.sh build-fuzz

run: $(DEPS_OK)
	@$(MAKE) --no-print-directory _run
_run: $(BUILD)/gyroflume
	@mkdir -p out/tug
	$(BUILD)/gyroflume run cases/tug.cfg -o out/tug/run.h5 --cache out/tug/cache

test: $(DEPS_OK)
	@sh tests/check_includes.sh
	@$(MAKE) --no-print-directory _test
_test: $(BUILD)/gyroflume $(TEST_BIN) $(BENCH_BIN) $(REPLAY_BIN)
	@sh tests/run_tests.sh $(BUILD) $(if $(filter 1,$(SANITIZE)),--light)

# gyroflume batch --slurm on a one-node Slurm started in a temporary folder (root; installs
# .ci/packages-slurm.txt; about a minute)
test-slurm: $(DEPS_OK)
	@$(MAKE) --no-print-directory _test-slurm
_test-slurm: $(BUILD)/gyroflume
	@sh tests/slurm_batch.sh $(BUILD)/gyroflume

bench: $(DEPS_OK)
	@$(MAKE) --no-print-directory _bench
_bench: $(BUILD)/gyroflume $(BENCH_BIN)
	@sh tests/run_bench.sh $(BUILD)

# The install tree. The installed binary finds its data in PREFIX/share/gyroflume from its own
# location (PREFIX/bin/..; solver/cli/cli.h, gf_cli_data_file), so no path is compiled in and one
# build installs under any PREFIX or DESTDIR. The man page and the bash completion are made
# from the program's help texts (.ci/gen-man.sh, .ci/gen-completion.sh). The library's headers
# (all but the command line's, solver/cli/) keep the source folders, so that their own includes
# ("solver/base/status.h") resolve with -I PREFIX/include/gyroflume (the pkg-config Cflags;
# solver/io/h5_util.h needs hdf5.h, hence the HDF5 flags there). The library is static only: the
# libraries it needs are in Libs (not Libs.private), so `pkg-config --libs gyroflume` links.
INST      = $(DESTDIR)$(PREFIX)
INST_DATA = $(INST)/share/gyroflume
INST_DOC  = $(INST)/share/doc/gyroflume
INST_INC  = $(INST)/include/gyroflume
LIB_HDR   := $(filter-out solver/cli/%,$(wildcard mesh/*.h bodies/*.h solver/*/*.h cases/*.h postproc/*.h))
HDF5_CFLAGS := $(shell pkg-config --cflags hdf5-serial 2>/dev/null)

$(BUILD)/gyroflume.1: $(BUILD)/gyroflume .ci/gen-man.sh
	sh .ci/gen-man.sh $(BUILD)/gyroflume > $@.tmp && mv $@.tmp $@

$(BUILD)/gyroflume.bash: $(BUILD)/gyroflume .ci/gen-completion.sh
	sh .ci/gen-completion.sh $(BUILD)/gyroflume > $@.tmp && mv $@.tmp $@

# Rewritten on every install (PREFIX is only known then).
$(BUILD)/gyroflume.pc: FORCE
	@mkdir -p $(BUILD)
	@{ echo 'prefix=$(PREFIX)'; echo 'libdir=$${prefix}/lib'; echo 'includedir=$${prefix}/include/gyroflume'; echo; \
	   echo 'Name: gyroflume'; \
	   echo 'Description: numerical wave flume for ships with gyrostabilisers (static library)'; \
	   echo 'Version: $(VERSION)'; \
	   echo 'Cflags: $(strip -I$${includedir} $(HDF5_CFLAGS))'; \
	   echo 'Libs: $(strip -L$${libdir} -lgyroflume $(LDLIBS) -fopenmp $(filter -fsanitize%,$(OPT)))'; } > $@

install: $(DEPS_OK)
	@$(MAKE) --no-print-directory _install
_install: $(BUILD)/gyroflume $(BUILD)/libgyroflume.a $(BUILD)/gyroflume.1 $(BUILD)/gyroflume.bash $(BUILD)/gyroflume.pc
	install -d $(INST)/bin $(INST)/lib/pkgconfig $(INST)/share/man/man1 \
	    $(INST)/share/bash-completion/completions $(INST_DATA)/cases/studies $(INST_DATA)/cases/scatter $(INST_DOC)
	install -m 755 $(BUILD)/gyroflume $(INST)/bin/gyroflume
	install -m 644 cases/*.cfg cases/README.md $(INST_DATA)/cases/
	install -m 644 cases/studies/*.cfg cases/studies/*.tsv cases/studies/README.md $(INST_DATA)/cases/studies/
	install -m 755 cases/studies/run_paper_studies.sh $(INST_DATA)/cases/studies/
	install -m 644 cases/scatter/*.csv $(INST_DATA)/cases/scatter/
	install -m 644 README.md docs/VALIDATION.md docs/OPERABILITY.md LICENSE $(INST_DOC)/
	install -m 644 $(BUILD)/gyroflume.1 $(INST)/share/man/man1/gyroflume.1
	install -m 644 $(BUILD)/gyroflume.bash $(INST)/share/bash-completion/completions/gyroflume
	install -m 644 $(BUILD)/libgyroflume.a $(INST)/lib/libgyroflume.a
	install -m 644 $(BUILD)/gyroflume.pc $(INST)/lib/pkgconfig/gyroflume.pc
	@for h in $(LIB_HDR); do install -D -m 644 $$h $(INST_INC)/$$h || exit 1; done
	@echo "installed into $(INST) ($(words $(LIB_HDR)) headers under include/gyroflume)"

uninstall:
	rm -f $(INST)/bin/gyroflume $(INST)/lib/libgyroflume.a $(INST)/lib/pkgconfig/gyroflume.pc \
	    $(INST)/share/man/man1/gyroflume.1 $(INST)/share/bash-completion/completions/gyroflume
	rm -rf $(INST_DATA) $(INST_DOC) $(INST_INC)

FORCE:

clean:
	rm -rf build build-san build-fuzz build-nompi

# Header dependencies of every object, the tests' and benches' too, so that a changed struct
# layout rebuilds everything that uses it.
-include $(BUILD)/obj/solver/cli/main.d $(TEST_HOBJ:.o=.d) $(LIB_OBJ:.o=.d) $(TEST_BIN:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d) \
         $(BENCH_BIN:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d) $(FUZZ_NAME:%=$(BUILD)/obj/tests/fuzz/fuzz_%.d) \
         $(BUILD)/obj/tests/fuzz/replay_main.d
.SECONDARY:
