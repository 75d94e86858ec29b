# rattle: plain Makefile.  Sources by wildcard, objects under build/,
# automatic header dependencies, sanitizer builds as separate trees.
#
#   make            build ./rattle
#   make run        build and start the explorer on the paper's parameters
#   make test       build and run every test (plain, ASan+UBSan, TSan, CLI, TUI)
#   make bench      benchmarks (figures, not tests)
#   make screenshots regenerate screenshots/ from the real program
#   make readme     regenerate the README section "Reproducing the paper"
#   make clean

CC      ?= cc
ifeq ($(origin CC),default)
CC      := gcc
endif
STD     := -std=c17
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
           -Wformat=2 -Wpointer-arith -Wcast-qual -Wundef -Wvla \
           -Wold-style-definition -Wmissing-declarations -Wredundant-decls \
           -Wnull-dereference -Wdouble-promotion -Wno-unused-parameter
DEFS    := -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -D_XOPEN_SOURCE_EXTENDED
OPT     ?= -O2
CURSES_CFLAGS := $(shell pkg-config --cflags ncursesw 2>/dev/null)
CURSES_LIBS   := $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw)
CFLAGS_ALL = $(STD) $(OPT) -g $(WARN) $(DEFS) -Iinclude $(CURSES_CFLAGS) $(CFLAGS)
LDLIBS_ALL = $(CURSES_LIBS) -lpthread -lm $(LDLIBS)

SRC      := $(sort $(wildcard src/*.c src/*/*.c src/*/*/*.c))
MAIN_SRC := src/main.c
LIB_SRC  := $(filter-out $(MAIN_SRC),$(SRC))
TEST_SRC := $(sort $(wildcard tests/unit/*.c))
BENCH_SRC:= $(sort $(wildcard tests/bench/*.c))

OBJ_DIR  := build/obj
ASAN_DIR := build/asan
TSAN_DIR := build/tsan

objs = $(patsubst %.c,$(1)/%.o,$(2))

.PHONY: all run test bench screenshots readme clean deps unit asan tsan fuzz-libfuzzer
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

./rattle: $(call objs,$(OBJ_DIR),$(SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $^ -o $@ $(LDLIBS_ALL)

build/test_unit: $(call objs,$(OBJ_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $^ -o $@ $(LDLIBS_ALL)

build/bench: $(call objs,$(OBJ_DIR),$(LIB_SRC) $(BENCH_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $^ -o $@ $(LDLIBS_ALL)

# --- ASan + UBSan ----------------------------------------------------------
ASAN_FLAGS := -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer
$(ASAN_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC asan $<")
	$(Q)$(CC) $(CFLAGS_ALL) -O1 $(ASAN_FLAGS) -MMD -MP -c $< -o $@
$(ASAN_DIR)/test_unit: $(call objs,$(ASAN_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(ASAN_FLAGS) $^ -o $@ $(LDLIBS_ALL)
$(ASAN_DIR)/rattle: $(call objs,$(ASAN_DIR),$(SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(ASAN_FLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- fuzz targets (tests/fuzz): the tile parser and the ':' prompt ----------
# $(ASAN_DIR)/fuzz_NAME: a bounded random-mutation driver, run by the CLI
# tests; make fuzz-libfuzzer: the same targets under clang's libFuzzer.
FUZZ_NAMES := tile prompt
$(ASAN_DIR)/fuzz_%: $(ASAN_DIR)/tests/fuzz/fuzz_%.o $(ASAN_DIR)/tests/fuzz/driver.o $(call objs,$(ASAN_DIR),$(LIB_SRC))
	$(Q)$(CC) $(CFLAGS_ALL) $(ASAN_FLAGS) $^ -o $@ $(LDLIBS_ALL)
fuzz-libfuzzer: $(foreach n,$(FUZZ_NAMES),build/libfuzzer/fuzz_$(n))
build/libfuzzer/fuzz_%: tests/fuzz/fuzz_%.c $(LIB_SRC)
	@mkdir -p $(dir $@)
	$(Q)clang $(STD) -O1 -g $(DEFS) -Iinclude $(CURSES_CFLAGS) -fsanitize=fuzzer,address,undefined,float-cast-overflow -fno-sanitize-recover=all $^ -o $@ $(LDLIBS_ALL)

# --- TSan (threads: engine, jobs) --------------------------------------------
TSAN_FLAGS := -fsanitize=thread -fno-omit-frame-pointer
$(TSAN_DIR)/%.o: %.c | build/.deps-ok
	@mkdir -p $(dir $@)
	@$(if $(Q),echo "  CC tsan $<")
	$(Q)$(CC) $(CFLAGS_ALL) -O1 $(TSAN_FLAGS) -MMD -MP -c $< -o $@
$(TSAN_DIR)/test_unit: $(call objs,$(TSAN_DIR),$(LIB_SRC) $(TEST_SRC))
	@$(if $(Q),echo "  LD      $@")
	$(Q)$(CC) $(CFLAGS_ALL) $(TSAN_FLAGS) $^ -o $@ $(LDLIBS_ALL)

# --- entry points -------------------------------------------------------------
run: ./rattle
	./rattle

test: ./rattle build/test_unit $(ASAN_DIR)/test_unit $(ASAN_DIR)/rattle $(TSAN_DIR)/test_unit \
      $(foreach n,$(FUZZ_NAMES),$(ASAN_DIR)/fuzz_$(n))
	@sh tests/run.sh

bench: ./rattle build/bench
	@sh tests/bench/run.sh

screenshots: ./rattle
	@sh tests/screenshots.sh

# the README section "Reproducing the paper", from the program's own output
readme: ./rattle
	@sh tests/readme_paper.sh

clean:
	rm -rf build rattle

-include $(shell find build -name '*.d' 2>/dev/null)
