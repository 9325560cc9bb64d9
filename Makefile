# gyroflume: numerical wave flume for ships with gyrostabilisers.
#   make            build build/gyroflume (installs missing Debian packages when root)
#   make run        build and run the default tug case (cases/tug.cfg)
#   make test       build and run the whole test suite (cmocka; the benchmarks are built, not run)
#   make test SANITIZE=1   the same under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench      speed and memory figures (never part of the tests)
#   make install PREFIX=/usr/local
# Sources are found by wildcard: every .c under mesh/ bodies/ solver/*/ cases/ postproc/
# goes into the library; tests/test_*.c are cmocka programs; tests/bench_*.c benchmarks.

VERSION  := 0.3.1
GIT_REV  := $(shell git describe --always --dirty --abbrev=7 2>/dev/null || echo unknown)
PREFIX   ?= /usr/local
SANITIZE ?= 0
WERROR   ?= 1
CC       ?= cc

ifeq ($(SANITIZE),1)
BUILD    ?= build-san
OPT      := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
else
BUILD    ?= build
OPT      := -O2 -g -march=x86-64-v2
endif

PKG_CFLAGS := $(shell pkg-config --cflags hdf5-serial libconfig cmocka 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs hdf5-serial libconfig 2>/dev/null)
CFLAGS   += -std=c11 -D_GNU_SOURCE $(OPT) -fopenmp -Wall -Wextra -Wno-format-truncation $(if $(filter 1,$(WERROR)),-Werror) \
            -I. -I/usr/include/suitesparse -I/usr/include/x86_64-linux-gnu/openblas-openmp $(PKG_CFLAGS) \
            -DGF_SOURCE_DIR='"$(CURDIR)"'
LDLIBS   += $(PKG_LIBS) -lgmsh -lumfpack -lklu -lamd -lsuitesparseconfig -lopenblas -lm
LDFLAGS  += -fopenmp $(filter -fsanitize%,$(OPT))

LIB_SRC   := $(filter-out solver/cli/main.c,$(wildcard mesh/*.c bodies/*.c solver/*/*.c cases/*.c postproc/*.c))
LIB_OBJ   := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
TEST_SRC  := $(wildcard tests/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_HELP := $(wildcard tests/support/*.c)
TEST_HOBJ := $(TEST_HELP:%.c=$(BUILD)/obj/%.o)
BENCH_SRC := $(wildcard tests/bench_*.c)
BENCH_BIN := $(BENCH_SRC:tests/%.c=$(BUILD)/tests/%)
DEPS_OK   := $(BUILD)/.deps-ok

.PHONY: all deps run test bench install clean
all: $(DEPS_OK)
	@$(MAKE) --no-print-directory $(BUILD)/gyroflume

deps: $(DEPS_OK)
$(DEPS_OK): .ci/packages.txt .ci/install-deps.sh
	@sh .ci/install-deps.sh
	@mkdir -p $(BUILD) && touch $@

# Everything depends on the package check, so a fresh Debian machine needs only `make`.
# pkg-config flags are read when make starts; if packages were just installed the
# recursive call picks them up.
$(BUILD)/obj/%.o: %.c $(DEPS_OK)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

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

run: $(DEPS_OK)
	@$(MAKE) --no-print-directory $(BUILD)/gyroflume
	$(BUILD)/gyroflume run cases/tug.cfg

test: $(DEPS_OK)
	@sh tests/check_includes.sh
	@$(MAKE) --no-print-directory $(BUILD)/gyroflume $(TEST_BIN) $(BENCH_BIN)
	@sh tests/run_tests.sh $(BUILD)

bench: $(DEPS_OK)
	@$(MAKE) --no-print-directory $(BUILD)/gyroflume $(BENCH_BIN)
	@sh tests/run_bench.sh $(BUILD)

install: $(DEPS_OK)
	@$(MAKE) --no-print-directory $(BUILD)/gyroflume
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/gyroflume/cases
	install -m 755 $(BUILD)/gyroflume $(DESTDIR)$(PREFIX)/bin/gyroflume
	install -m 644 cases/*.cfg $(DESTDIR)$(PREFIX)/share/gyroflume/cases/

clean:
	rm -rf build build-san

# Header dependencies of every object, the tests' and benches' too, so that a changed struct
# layout rebuilds everything that uses it.
-include $(BUILD)/obj/solver/cli/main.d $(TEST_HOBJ:.o=.d) $(LIB_OBJ:.o=.d) $(TEST_BIN:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d) \
         $(BENCH_BIN:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.d)
.SECONDARY:
