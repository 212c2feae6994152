# boomsim — build, run, test and bench.
#   make run     install missing Debian packages, build, run the default scene
#   make test    install missing Debian packages, build, run the tests (with a
#                single-node Slurm of their own: tests/test_slurm.sh)
#   make bench   speed and memory figures (never part of the tests)
#   make sanitize  build and run the tests under AddressSanitizer + UBSan
#   make fuzz    the libFuzzer targets of the readers (fuzz/), FUZZ_TIME s each
#   make check-report  the report pages in headless Chromium; pages and screenshots
#                      are kept in build/check-report/ to look at
CC      ?= cc
BUILD   ?= build
OPT     ?= -O2
EXTRA_CFLAGS ?=
EXTRA_LDFLAGS ?=
CFLAGS  = -std=c11 $(OPT) -g -Wall -Wextra -Werror -D_DEFAULT_SOURCE \
          -Isrc -Irender -I$(BUILD) -I/usr/include/x86_64-linux-gnu -I/usr/include/plplot \
          -I/usr/include/libpng16 $(EXTRA_CFLAGS)
CORE_LIBS   = -lode -lcjson -lfftw3 -lnlopt -llapacke -llapack -lblas -lplplot -lm -lpthread
RENDER_LIBS = -lOSMesa -lpng16
LDFLAGS = $(EXTRA_LDFLAGS)

CORE_SRC   = $(wildcard src/*/*.c)
RENDER_SRC = $(wildcard render/*.c)
APP_SRC    = $(wildcard app/*.c)
TEST_SRC   = $(wildcard tests/test_*.c)
CORE_OBJ   = $(CORE_SRC:src/%.c=$(BUILD)/src/%.o) $(BUILD)/default_scene.o
RENDER_OBJ = $(RENDER_SRC:render/%.c=$(BUILD)/render/%.o)
APP_OBJ    = $(APP_SRC:app/%.c=$(BUILD)/app/%.o)
TESTS      = $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
HEADERS    = $(wildcard src/*/*.h render/*.h tests/*.h)

PROGRAMS   = $(BUILD)/boomsim $(BUILD)/boomsim-render

all: $(PROGRAMS) $(TESTS)

deps:
	@scripts/install-deps.sh

run: deps
	@$(MAKE) --no-print-directory $(PROGRAMS)
	$(BUILD)/boomsim run

test: deps
	@$(MAKE) --no-print-directory $(TESTS) $(PROGRAMS)
	@tests/run.sh tests/check_layers.sh $(TESTS) tests/test_slurm.sh

bench:
	@scripts/install-deps.sh bench
	@$(MAKE) --no-print-directory $(PROGRAMS)
	@bench/run.sh $(BUILD)/boomsim

sanitize:
	@$(MAKE) --no-print-directory BUILD=build-san OPT=-O1 \
	  EXTRA_CFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
	  EXTRA_LDFLAGS="-fsanitize=address,undefined" \
	  build-san/boomsim build-san/boomsim-render $(TEST_SRC:tests/%.c=build-san/tests/%)
	@BOOMSIM_BIN=build-san/boomsim ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp tests/run.sh $(TEST_SRC:tests/%.c=build-san/tests/%)

# libFuzzer targets of the readers (fuzz/): built with Debian's clang under
# ASan + UBSan into build-fuzz/, each run FUZZ_TIME seconds from a seed corpus
FUZZ_TARGETS = scene override csv sweep
FUZZ_TIME ?= 60
fuzz: deps
	@$(MAKE) --no-print-directory CC=clang BUILD=build-fuzz OPT=-O1 \
	  EXTRA_CFLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -Wno-error" \
	  $(FUZZ_TARGETS:%=build-fuzz/fuzz/fuzz_%)
	@fuzz/run.sh build-fuzz $(FUZZ_TIME) $(FUZZ_TARGETS)

$(BUILD)/fuzz/fuzz_%: fuzz/fuzz_%.c fuzz/fuzz_common.h $(BUILD)/libboomsim.a $(HEADERS)
	@mkdir -p $(BUILD)/fuzz
	$(CC) $(CFLAGS) -fsanitize=fuzzer,address,undefined -o $@ $< $(BUILD)/libboomsim.a $(CORE_LIBS)

check-report: deps
	@$(MAKE) --no-print-directory $(BUILD)/boomsim $(BUILD)/tests/test_report
	@mkdir -p $(BUILD)/check-report
	@REPORT_KEEP=$(CURDIR)/$(BUILD)/check-report tests/run.sh $(BUILD)/tests/test_report

$(BUILD)/default_scene.c: scenes/kappaun2021.json
	@mkdir -p $(BUILD)
	@{ echo '/* generated from scenes/kappaun2021.json */'; \
	   echo 'const char bs_default_scene_json[] = {'; \
	   od -An -v -tx1 scenes/kappaun2021.json | sed 's/ *\([0-9a-f][0-9a-f]\)/0x\1,/g'; \
	   echo '0x00};'; } > $@

$(BUILD)/default_scene.o: $(BUILD)/default_scene.c
	$(CC) $(CFLAGS) -c -o $@ $<

$(BUILD)/src/%.o: src/%.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c -o $@ $<

$(BUILD)/render/%.o: render/%.c $(HEADERS)
	@mkdir -p $(BUILD)/render
	$(CC) $(CFLAGS) -c -o $@ $<

$(BUILD)/app/%.o: app/%.c $(HEADERS)
	@mkdir -p $(BUILD)/app
	$(CC) $(CFLAGS) -c -o $@ $<

$(BUILD)/libboomsim.a: $(CORE_OBJ)
	@mkdir -p $(BUILD)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/librender.a: $(RENDER_OBJ)
	@mkdir -p $(BUILD)
	@rm -f $@
	ar rcs $@ $^

# the simulator does not link the renderer (OSMesa and LLVM): `boomsim render`
# runs boomsim-render, built beside it
$(BUILD)/boomsim: $(APP_OBJ) $(BUILD)/libboomsim.a
	$(CC) $(LDFLAGS) -o $@ $(APP_OBJ) $(BUILD)/libboomsim.a $(CORE_LIBS)

$(BUILD)/boomsim-render: render/cli/boomsim_render.c $(BUILD)/librender.a $(BUILD)/libboomsim.a $(HEADERS)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(BUILD)/librender.a $(BUILD)/libboomsim.a $(RENDER_LIBS) $(CORE_LIBS)

# test programs: tests/test_render_*.c also link the renderer
$(BUILD)/tests/test_%: tests/test_%.c $(BUILD)/librender.a $(BUILD)/libboomsim.a $(HEADERS)
	@mkdir -p $(BUILD)/tests
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(BUILD)/librender.a $(BUILD)/libboomsim.a $(RENDER_LIBS) $(CORE_LIBS)

clean:
	rm -rf build build-san build-fuzz

.PHONY: all deps run test bench sanitize fuzz check-report clean
