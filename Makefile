# rattle: plain Makefile.  Sources by wildcard, objects under build/,
# automatic header dependencies, sanitizer and clang builds as separate trees.
# Every target works with make -j.
#
#   make            build ./rattle
#   make run        build and start the explorer on the paper's parameters
#   make test       build every tree and run every suite, as one make graph:
#                   unit (plain, ASan+UBSan built by clang, TSan), CLI, TUI,
#                   golden screens
#   make unit       build and run the plain unit tests (make unit T=name filters)
#   make asan       build the ASan+UBSan tree (by clang if installed) and run
#                   its unit tests
#   make tsan       build the TSan tree and run the tests that start threads
#   make clang      build the clang tree (-Werror) and run all its unit tests
#   make golden     regenerate the golden screens tests/golden/*.txt
#   make bench      benchmarks (figures, not tests)
#   make screenshots regenerate screenshots/ from the real program
#   make readme     regenerate the README section "Reproducing the paper"
#   make install    install binary, man page, bash and zsh completions
#   make uninstall  remove what make install installed
#   make clean
#
# Variables: CC, CFLAGS, LDFLAGS, LDLIBS (appended to the project's own),
# OPT (default -O2), WERROR=1 (warnings are errors), V=1 (show commands),
# CLANG (the compiler of the ASan and clang trees; empty: ASan by CC),
# PREFIX (default /usr/local), DESTDIR (staging root for packagers).

CC      ?= cc
ifeq ($(origin CC),default)
CC      := gcc
endif
STD     := -std=c17
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wformat=2 -Wpointer-arith -Wcast-qual -Wundef -Wvla \
           -Wold-style-definition -Wmissing-declarations -Wredundant-decls \
           -Wnull-dereference -Wdouble-promotion -Wno-unused-parameter \
           $(if $(filter 1,$(WERROR)),-Werror)
DEFS    := -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -D_XOPEN_SOURCE_EXTENDED
OPT     ?= -O2
# the unit tests' own files (tests/unit: references, samplers, fixtures) in
# the plain tree: -O1 compiles them in about 0.7 of -O2's time; the code
# under test is OPT's (and with OPT other than -O2 or -O3, so are they)
TEST_OPT?= $(if $(filter -O2 -O3,$(OPT)),-O1)
CURSES_CFLAGS := $(shell pkg-config --cflags ncursesw 2>/dev/null)
CURSES_LIBS   := $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw)
CFLAGS_ALL = $(STD) $(OPT) -g $(WARN) $(DEFS) -Iinclude $(CURSES_CFLAGS) $(CFLAGS)
LDLIBS_ALL = $(CURSES_LIBS) -lpthread -lm $(LDLIBS)
NPROC   := $(shell nproc 2>/dev/null || getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)
ifeq ($(origin CLANG),undefined)
CLANG   := $(shell command -v clang 2>/dev/null)
endif

SRC      := $(sort $(wildcard src/*.c src/*/*.c src/*/*/*.c))
MAIN_SRC := src/main.c
LIB_SRC  := $(filter-out $(MAIN_SRC),$(SRC))
TEST_SRC := $(sort $(wildcard tests/unit/*.c))
BENCH_SRC:= $(sort $(wildcard tests/bench/*.c))

OBJ_DIR  := build/obj
ASAN_DIR := build/asan
TSAN_DIR := build/tsan
CLANG_DIR:= build/clang

objs = $(patsubst %.c,$(1)/%.o,$(2))
# the unit-test runner counts the threads each case starts (tests/unit/main.c)
TEST_LINK := -Wl,--wrap=pthread_create

.PHONY: all run test test-build bench screenshots readme clean deps unit asan tsan clang \
        golden install uninstall fuzz-libfuzzer
all: ./rattle

# --- prerequisites: fail early with a message a person can act on ---------
build/.deps-ok:
	@command -v $(CC) >/dev/null 2>&1 || { \
	  echo "rattle: no C compiler ($(CC)). Install it with: sudo apt-get install build-essential" >&2; exit 1; }
	@printf '#include <curses.h>\nint main(void){return 0;}\n' | \
	  $(CC) $(CURSES_CFLAGS) -x c - -o /dev/null $(CURSES_LIBS) 2>/dev/null || { \
	  echo "rattle: the ncurses development files are missing. Install them with: sudo apt-get install libncurses-dev" >&2; exit 1; }
	@mkdir -p build && touch $@
deps: build/.deps-ok

# --- plain build ------------------------------------------------------------
# V=1 shows the full commands
Q := $(if $(V),,@)

$(OBJ_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CFLAGS_ALL) -MMD -MP -c $< -o $@
$(OBJ_DIR)/tests/unit/%.o: tests/unit/%.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC      $<")
	$(Q)$(CC) $(CFLAGS_ALL) $(TEST_OPT) -MMD -MP -c $< -o $@

./rattle: $(call objs,$(OBJ_DIR),$(SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)

build/test_unit: $(call objs,$(OBJ_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(LDFLAGS) $(TEST_LINK) $^ -o $@ $(LDLIBS_ALL)

build/bench: $(call objs,$(OBJ_DIR),$(LIB_SRC) $(BENCH_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- ASan + UBSan ----------------------------------------------------------
# The sanitizer trees carry line tables only (-g1): enough for file:line in
# every report, and a quarter less compile time than full debug info.
# The ASan tree is also the second compiler's build: with clang installed it
# is built by clang, always with -Werror (clang's warnings are its front
# end's, the same at any -O and with the sanitizers), so every source, every
# unit test and the fuzz drivers pass clang's warnings, and all the unit
# tests run built by clang.  Without clang it is built by $(CC).
SAN_DEBUG  := -g1
ASAN_FLAGS := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
ASAN_CC     = $(or $(CLANG),$(CC))
ASAN_CFLAGS = $(if $(CLANG),$(CLANG_CFLAGS),$(CFLAGS_ALL))
$(ASAN_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC asan $<")
	$(Q)$(ASAN_CC) $(ASAN_CFLAGS) -O1 $(SAN_DEBUG) $(ASAN_FLAGS) -MMD -MP -c $< -o $@
$(ASAN_DIR)/test_unit: $(call objs,$(ASAN_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(ASAN_CC) $(ASAN_CFLAGS) $(ASAN_FLAGS) $(LDFLAGS) $(TEST_LINK) $^ -o $@ $(LDLIBS_ALL)
$(ASAN_DIR)/rattle: $(call objs,$(ASAN_DIR),$(SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(ASAN_CC) $(ASAN_CFLAGS) $(ASAN_FLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- fuzz targets (tests/fuzz): the tile parser and the ':' prompt ----------
# $(ASAN_DIR)/fuzz_NAME: a bounded random-mutation driver, run by the CLI
# tests; make fuzz-libfuzzer: the same targets under clang's libFuzzer.
FUZZ_NAMES := tile prompt
$(ASAN_DIR)/fuzz_%: $(ASAN_DIR)/tests/fuzz/fuzz_%.o $(ASAN_DIR)/tests/fuzz/driver.o $(call objs,$(ASAN_DIR),$(LIB_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(ASAN_CC) $(ASAN_CFLAGS) $(ASAN_FLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)
# (their objects are kept: make would delete them as intermediates and relink)
.SECONDARY: $(ASAN_DIR)/tests/fuzz/driver.o $(foreach n,$(FUZZ_NAMES),$(ASAN_DIR)/tests/fuzz/fuzz_$(n).o)
fuzz-libfuzzer: $(foreach n,$(FUZZ_NAMES),build/libfuzzer/fuzz_$(n))
build/libfuzzer/fuzz_%: tests/fuzz/fuzz_%.c $(LIB_SRC)
	@mkdir -p $(dir $@)
	$(Q)clang $(STD) -O1 -g $(DEFS) -Iinclude $(CURSES_CFLAGS) -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- TSan (threads: engine, jobs) --------------------------------------------
TSAN_FLAGS := -fsanitize=thread -fno-omit-frame-pointer
TSAN_OPT   := -O1
# The numerical core (src/core: no globals, no threads, it reads and writes
# only what its caller passes) is compiled without TSan's instrumentation,
# which slows its arithmetic several times over (the TSan suite: 61 CPU-s
# instrumented, 25 not): races are checked on every access of the code that
# shares memory between threads (jobs, engine, views, tests), not on the
# core's own accesses to a caller's buffers.  Uninstrumented, the core's
# objects are the plain tree's (build/obj): the TSan tree links those
# instead of compiling the core a second time.  TSAN_CORE=1 instruments the
# core too (into build/tsan/src/core).
TSAN_CORE ?=
$(TSAN_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC tsan $<")
	$(Q)$(CC) $(CFLAGS_ALL) $(TSAN_OPT) $(SAN_DEBUG) $(TSAN_FLAGS) -MMD -MP -c $< -o $@
# TSan checks data races, so the TSan tree runs only the unit tests that
# start threads: those declared TEST_THREADS (tests/unit/testlib.h).  The
# rule cannot miss one: every tree's runner counts the threads each case
# starts (pthread_create is wrapped at link time) and fails a TEST case that
# starts any.  So the tree compiles only the test files with a TEST_THREADS
# case (and the helpers of tests/unit that are not test files), and every
# layer but the command line: of it only the tile files the basin job tests
# read, with the option and JSON helpers those use, and the safe chart's
# drawing.  A threaded test of another CLI file links only if that file is
# listed here.
TSAN_SRC  := $(filter-out src/cli/%,$(LIB_SRC)) src/cli/basin_files.c src/cli/opt.c src/cli/common.c \
             src/cli/safe_plot.c
THREADS_MARK := ^TEST_THREADS(
TSAN_TESTS:= $(filter-out tests/unit/test_%,$(TEST_SRC)) \
             $(shell grep -l '$(THREADS_MARK)' $(filter tests/unit/test_%,$(TEST_SRC)) /dev/null)
TSAN_OBJS  = $(if $(TSAN_CORE),$(call objs,$(TSAN_DIR),$(TSAN_SRC)), \
               $(call objs,$(OBJ_DIR),$(filter src/core/%,$(TSAN_SRC))) \
               $(call objs,$(TSAN_DIR),$(filter-out src/core/%,$(TSAN_SRC))))
# (a stamp names the core's mode, so that switching TSAN_CORE relinks)
TSAN_MODE := $(TSAN_DIR)/.core-$(if $(TSAN_CORE),instrumented,plain)
$(TSAN_MODE):
	@mkdir -p $(dir $@) && rm -f $(TSAN_DIR)/.core-* && touch $@
$(TSAN_DIR)/test_unit: $(TSAN_OBJS) $(call objs,$(TSAN_DIR),$(TSAN_TESTS)) $(TSAN_MODE)
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(TSAN_FLAGS) $(LDFLAGS) $(TEST_LINK) $(filter %.o,$^) -o $@ $(LDLIBS_ALL)

# --- clang (a second compiler's warnings; always -Werror) -------------------
# make test builds the ASan tree with clang (above); make clang builds a
# full plain clang tree and runs all its unit tests.
CLANG_CFLAGS = $(filter-out -Werror,$(CFLAGS_ALL)) -Werror
$(CLANG_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC clang $<")
	$(Q)$(CLANG) $(CLANG_CFLAGS) -MMD -MP -c $< -o $@
$(CLANG_DIR)/test_unit: $(call objs,$(CLANG_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CLANG) $(CLANG_CFLAGS) $(LDFLAGS) $(TEST_LINK) $^ -o $@ $(LDLIBS_ALL)
$(CLANG_DIR)/rattle: $(call objs,$(CLANG_DIR),$(SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CLANG) $(CLANG_CFLAGS) $(LDFLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- entry points -------------------------------------------------------------
run: ./rattle
	./rattle

# make test builds the plain tree first, then runs one make graph of the
# other trees and every suite: each suite (a phony suite-NAME target from
# tests/run.sh --makefile) starts as soon as the binaries it runs are
# linked, while the other trees still compile, so both cores stay busy to
# the end.  (In one graph of all three trees make would link none of them
# before it had started every object of all three: the suites that need
# only the plain tree, the explorer's mostly waiting on tmux, would start
# last instead of first.)  It runs TEST_MAKE_JOBS jobs at once (default:
# cores + 2, as the tmux suites mostly wait on the screen) unless make was
# already given -j (then the sub-make shares the parent's job slots).
TEST_BINS := ./rattle build/test_unit $(ASAN_DIR)/test_unit $(ASAN_DIR)/rattle \
             $(TSAN_DIR)/test_unit \
             $(foreach n,$(FUZZ_NAMES),$(ASAN_DIR)/fuzz_$(n))
TEST_MAKE_JOBS ?= $(shell echo $$(( $(NPROC) + 2 )))
test: build/.deps-ok
	@CLANG="$(CLANG)" sh tests/run.sh --makefile >build/suites.mk
	@case "$(MAKEFLAGS)" in *-j*|*jobserver*) j= ;; *) j=-j$(TEST_MAKE_JOBS) ;; esac; \
	  $(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) $$j ./rattle build/test_unit; \
	  $(MAKE) --no-print-directory -f $(firstword $(MAKEFILE_LIST)) -f build/suites.mk $$j test-suites; \
	  st=$$?; CLANG="$(CLANG)" sh tests/run.sh --summary && exit $$st
test-build: $(TEST_BINS)

unit: build/test_unit
	build/test_unit $(T)
asan: $(ASAN_DIR)/test_unit $(ASAN_DIR)/rattle
	$(ASAN_DIR)/test_unit $(T)
tsan: $(TSAN_DIR)/test_unit
	$(TSAN_DIR)/test_unit --threads $(T)
ifneq ($(CLANG),)
clang: $(CLANG_DIR)/test_unit $(CLANG_DIR)/rattle
	$(CLANG_DIR)/test_unit $(T)
else
clang:
	@echo "rattle: clang is not installed. Install it with: sudo apt-get install clang" >&2; exit 1
endif

# the golden screens of tests/golden/ (see tests/golden/README.md)
golden: ./rattle
	@sh tests/golden/test_golden.sh --regenerate

bench: ./rattle build/bench
	@sh tests/bench/run.sh

screenshots: ./rattle
	@sh tests/screenshots.sh

# the README section "Reproducing the paper", from the program's own output
readme: ./rattle
	@sh tests/readme_paper.sh

# --- install ------------------------------------------------------------------
# The man page and the completions are generated by the program itself, from
# the same tables as --help.
PREFIX   ?= /usr/local
BINDIR   ?= $(PREFIX)/bin
MANDIR   ?= $(PREFIX)/share/man
BASHDIR  ?= $(PREFIX)/share/bash-completion/completions
ZSHDIR   ?= $(PREFIX)/share/zsh/site-functions
INSTALL  ?= install

build/rattle.1: ./rattle
	@mkdir -p build
	./rattle manpage > build/rattle.1 || { rm -f build/rattle.1; exit 1; }
build/rattle.bash: ./rattle
	@mkdir -p build
	./rattle completion bash > build/rattle.bash || { rm -f build/rattle.bash; exit 1; }
build/_rattle: ./rattle
	@mkdir -p build
	./rattle completion zsh > build/_rattle || { rm -f build/_rattle; exit 1; }

install: ./rattle build/rattle.1 build/rattle.bash build/_rattle
	$(INSTALL) -d "$(DESTDIR)$(BINDIR)" "$(DESTDIR)$(MANDIR)/man1" \
	  "$(DESTDIR)$(BASHDIR)" "$(DESTDIR)$(ZSHDIR)"
	$(INSTALL) -m 755 ./rattle "$(DESTDIR)$(BINDIR)/rattle"
	$(INSTALL) -m 644 build/rattle.1 "$(DESTDIR)$(MANDIR)/man1/rattle.1"
	$(INSTALL) -m 644 build/rattle.bash "$(DESTDIR)$(BASHDIR)/rattle"
	$(INSTALL) -m 644 build/_rattle "$(DESTDIR)$(ZSHDIR)/_rattle"

uninstall:
	rm -f "$(DESTDIR)$(BINDIR)/rattle" "$(DESTDIR)$(MANDIR)/man1/rattle.1" \
	  "$(DESTDIR)$(BASHDIR)/rattle" "$(DESTDIR)$(ZSHDIR)/_rattle"

clean:
	rm -rf build rattle

-include $(shell find build -name '*.d' 2>/dev/null)
